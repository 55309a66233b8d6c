ps_1_1
def c0, 1.0, 0.5, 0.0, 1.0
tex t0
texm3x2pad t1, t0_bx2
texm3x2tex t2, t0_bx2
mul_x2 r0, t0, v0
+ add_sat r0.a, 1-t0.a, c0_bias
mad_d2 r1.rgb, -t2, c0.b, r0
cnd r0, r0.a, r1, t0

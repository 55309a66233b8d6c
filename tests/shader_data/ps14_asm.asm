ps_1_4
def c1, 0.25, 0.5, 0.75, 1
texld r0, t0
texcrd r1.rgb, t1_dw.xyw
phase
texld r2, r0
texdepth r5
mov r0, r2.b
bem r3.rg, r0, r1
cmp r0, r1, -r2_x2, 1-c1

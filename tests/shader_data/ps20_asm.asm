ps_2_0
def c1, 0.5, 0.5, 0.5, 1.0
dcl t0.xy
dcl_pp t1
dcl_centroid v0
dcl_2d s0
dcl_cube s1
texld_pp r0, t0, s0
texldp r1, t1, s1
mad_sat r0, r0, c0, c1
mov oC0, r0
mov oDepth, r1.x

vs_3_0
def c10, 1.5, -2, 0.25, 1e10
defi i0, 3, 0, 1, 0
defb b0, true
dcl_position v0
dcl_texcoord1 v1
dcl_position o0
dcl_color o1.xy
dcl_2d s0
mova a0.x, v1.x
mov_sat r0, c[a0.x + 3].yzwx
loop aL, i0
  add r0.xy, r0, -v[aL]
endloop
if b0
 mul r1, r0, c0
else
 mov r1, c1
endif
setp_gt p0.x, r0.x, c0.y
(!p0.x) mov r1.x, c2.w
texldl r2, v1, s0
abs r3, -r2_abs
sincos r4.xy, r0.x
callnz l1, !p0.x
mov o0, r0
mov o1.xy, r1
ret
label l1
nrm r5.xyz, r0
ret

"""The course text's HLSL listings (course-listings.md, sections 4, 5 and 7) as written.

The listings keep the bugs of the original text; fxc reports them at these positions
(Microsoft's compiler, same sources): `pos` undeclared in the simplest vertex shader, then in
Appendix C first the unknown type `s_output2` and, with that fixed, the undeclared
`v_obj_color`.  The corrected listings must check without a message.
"""

from hlsl_helpers import messages

SIMPLEST_VS = '// the overall transformation matrix, set by the program\nfloat4x4 mvp;\n// output of the vertex shader, passed on to the pixel shader\nstruct s_vs_out\n{\n    float4 pos : POSITION;\n    float2 tex0 : TEXCOORD0;\n};\n// the input is only the object-space position from the vertex buffer\ns_vs_out main( float4 ipos : POSITION )\n{\n    s_vs_out o;\n    o.pos = mul( mvp, ipos );\n    // texture coordinates from the screen coordinates\n    o.tex0 = normalize( pos.xy );     // BUG in the original: `pos` is undeclared (meant ipos)\n    return o;\n}\n'

RINGS_PS = '// set by the program: time and the number of rings\nfloat time, rings = 5;\nfloat4 main( float2 tex0 : TEXCOORD0 ) : COLOR\n{\n    float a = atan2( tex0.x, tex0.y );\n    float rad = dot( tex0, tex0 );\n    return 0.5 * ( 1.0 + sin( a + rings * rad + time ) );\n}\n'

APPENDIX_C = "// world, inverse view and overall transformation matrices\nfloat4x4 world, iview, mvp;\n// direction of the light's rays\nfloat4 ldir;\n// colours of the direct and the ambient light\nfloat4 lcolor, acolor;\n// strength and size (exponent) of the highlight\nfloat slevel, spower;\n// material colour\nfloat4 color;\n\nstruct s_input  { float4 pos : POSITION; float3 nor : NORMAL; };\nstruct s_output { float4 pos : POSITION; float3 nor : TEXCOORD0; float3 eye : TEXCOORD1; };\n\ns_output vs_simple( s_input i )\n{\n    s_output o;\n    o.pos = mul( i.pos, mvp );\n    // the normal in world space\n    o.nor = mul( i.nor, (float3x3)world );\n    // direction to the viewer (along the view's z axis) from view into world space\n    o.eye = mul( float3(0, 0, -1), (float3x3)iview );\n    return o;\n}\n// Lambert's rule L.N\nfloat lambert_law( float3 L, float3 N )\n{\n    return max( 0, dot( -L, N ) );\n}\n// Phong's rule (R.V)^n\nfloat phong_law( float3 L, float3 N, float3 V )\n{\n    float3 R = reflect( L, N );\n    return slevel * pow( max( 0, dot( V, R ) ), spower );\n}\n// pixel shader\nfloat4 ps_phong( s_output2 i ) : COLOR        // BUG: no type s_output2 (meant s_output)\n{\n    float3 color = v_obj_color.rgb;           // BUG: v_obj_color is undeclared (meant the\n                                              // material colour; declare `float4 v_obj_color;`\n                                              // in place of `float4 color;`)\n    // every vector normalised\n    float3 N = normalize( i.nor );\n    float3 V = normalize( i.eye );\n    float3 L = normalize( ldir.xyz );\n    // ambient, diffuse and specular\n    float3 ambient  = acolor.rgb;\n    float3 diffuse  = lambert_law( L, N ) * lcolor.rgb;\n    float3 specular = phong_law( L, N, V ) * lcolor.rgb;\n    return float4( (ambient + diffuse) * color + specular, 1 );\n}\n"


def test_simplest_vertex_shader_reports_pos_undeclared():
    assert messages(SIMPLEST_VS, "main", "vs_2_0") == [
        "memory(15,25): error X3004: undeclared identifier 'pos'"]


def test_simplest_vertex_shader_corrected_checks_cleanly():
    fixed = SIMPLEST_VS.replace("normalize( pos.xy )", "normalize( ipos.xy )")
    assert fixed != SIMPLEST_VS
    assert messages(fixed, "main", "vs_2_0") == []


def test_rings_pixel_shader_checks_cleanly():
    assert messages(RINGS_PS, "main", "ps_2_0") == []


def test_appendix_c_stops_at_s_output2_then_v_obj_color():
    assert messages(APPENDIX_C, "ps_phong", "ps_2_0") == [
        "memory(37,18): error X3000: unrecognized identifier 's_output2'"]
    step2 = APPENDIX_C.replace("s_output2 i", "s_output i")
    assert messages(step2, "ps_phong", "ps_2_0") == [
        "memory(39,20): error X3004: undeclared identifier 'v_obj_color'"]


def test_appendix_c_corrected_checks_cleanly_for_both_entry_points():
    fixed = APPENDIX_C.replace("s_output2 i", "s_output i").replace(
        "float4 color;", "float4 v_obj_color;")
    assert messages(fixed, "ps_phong", "ps_2_0") == []
    assert messages(fixed, "vs_simple", "vs_2_0") == []

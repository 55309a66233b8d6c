"""The constant table and register allocation, against facts measured with fxc
9.29.952.3111 on the same sources (register numbers, sizes, order, flags, layout)."""

import struct

import pytest

from cg_helpers import compile_hlsl
from d3dx import D3DXCompileShader
from d3dx.shader.constant_table import parse_ctab

BASIC = """
float4 b;
float4 a;
float k;
float4x4 m;
sampler2D s;
float4 main(float2 t : TEXCOORD0, float4 c : COLOR0) : COLOR
{
    float4 x = tex2D(s, t) * a + b * k;
    return mul(x, m) + float4(0.5, 2, 3, 0.25) * c;
}
"""

SIZES = """
float4 b;
float4 a;
float2x4 n;
float k;
float4 z[3];
float4x4 m;
float3x3 q;
float4 main(float2 t : TEXCOORD0, float4 c : COLOR0) : COLOR
{
    float4 x = a + b * k + z[1] + z[0] + z[2];
    return mul(x, m) + mul(x.xy, n) + float4(mul(c.xyz, q), 1);
}
"""

MIXED = """
sampler2D sa;
sampler2D sb;
samplerCUBE sc;
float4 k = {1, 2, 3, 4};
struct L { float4 dir; float3 col; };
L lights[2];
float4 z : register(c10);
bool flag;
float4 main(float2 t : TEXCOORD0, float3 n : TEXCOORD1) : COLOR
{
    float4 x = texCUBE(sc, n) + tex2D(sb, t) * k + lights[1].dir + z;
    return flag ? x : float4(lights[0].col, 1);
}
"""


def regs(src, profile="ps_2_0", flags=0):
    _, table, _ = compile_hlsl(src, profile, flags=flags)
    return {n: (c.regset, c.index, c.count) for n, c in table.items()}


def test_used_uniforms_in_fxcs_order():
    # fxc: m c0 (4), b c4, a c5, k c6 -- larger first, declaration order among equals
    assert regs(BASIC) == {"m": (2, 0, 4), "b": (2, 4, 1), "a": (2, 5, 1), "k": (2, 6, 1),
                           "s": (3, 0, 1)}


def test_sizes_sort_first_and_column_major_matrices_take_columns():
    # fxc: n c0 (4: float2x4 column-major is 4 columns), m c4, z c8 (3), q c11 (3), b c14,
    # a c15, k c16
    assert regs(SIZES) == {"n": (2, 0, 4), "m": (2, 4, 4), "z": (2, 8, 3), "q": (2, 11, 3),
                           "b": (2, 14, 1), "a": (2, 15, 1), "k": (2, 16, 1)}


def test_literals_follow_the_uniforms():
    program, _, _ = compile_hlsl(BASIC, "ps_2_0")
    assert program.float_defs == ((7, (0.5, 2.0, 3.0, 0.25)),)      # fxc: def c7, 0.5, 2, 3, 0.25


def test_structs_defaults_bindings_and_samplers():
    # fxc: lights c0 (3 of its 4 registers are read), k c3 with its default, flag c4 (a bool
    # in a float register), z c10 (register(c10)), sb s0, sc s1; sa is unused and absent
    assert regs(MIXED) == {"lights": (2, 0, 3), "k": (2, 3, 1), "flag": (2, 4, 1),
                           "z": (2, 10, 1), "sb": (3, 0, 1), "sc": (3, 1, 1)}
    _, table, _ = compile_hlsl(MIXED, "ps_2_0")
    assert struct.unpack("<4f", table["k"].default) == (1.0, 2.0, 3.0, 4.0)
    assert table["flag"].type.type == 1 and table["flag"].type.cls == 0        # BOOL scalar
    lights = table["lights"].type
    assert (lights.cls, lights.rows, lights.columns, lights.elements) == (5, 1, 7, 2)
    assert [name for name, _ in lights.members] == ["dir", "col"]


def test_constant_table_interface_reads_members():
    _, _, ct = D3DXCompileShader(MIXED, None, None, "main", "ps_2_0", 0)
    h = ct.GetConstantByName(None, "lights[1].dir")
    desc = ct.GetConstantDesc(h)
    first = desc[0] if isinstance(desc, (list, tuple)) else desc
    assert first.RegisterIndex == 2 and first.Name == "dir"
    assert ct.GetSamplerIndex(ct.GetConstantByName(None, "sc")) == 1


def test_header_flags_creator_and_target():
    for flags, want in ((0, 0x100), (0x8, 0x108)):
        program, _, _ = compile_hlsl(BASIC, "ps_2_0", flags=flags)
        blob = program.comment("CTAB").data[4:]
        desc, _, got = parse_ctab(blob)
        assert got == want                  # fxc: the compile flags | NO_PRESHADER
        assert desc.Creator == "Microsoft (R) HLSL Shader Compiler 9.29.952.3111"
        target = struct.unpack_from("<I", blob, 24)[0]
        assert blob[target:target + 7] == b"ps_2_0\0"


def test_packmatrix_rowmajor_flag_makes_rows():
    _, table, _ = compile_hlsl(BASIC, "ps_2_0", flags=0x8)
    assert table["m"].type.cls == 2                         # MATRIX_ROWS
    _, table, _ = compile_hlsl("#pragma pack_matrix(column_major)\n" + BASIC, "ps_2_0",
                               flags=0x8)
    assert table["m"].type.cls == 3                         # the pragma wins


def test_ctab_layout_is_fxcs():
    # fxc's layout of BASIC's table: infos sorted by name at 28; a's name at 128, its type
    # at 132 shared by b (name at 148); k's name at 150 and type at 152; creator at 215;
    # 264 bytes in all (67 DWORDs with the FourCC)
    program, _, _ = compile_hlsl(BASIC, "ps_2_0")
    blob = program.comment("CTAB").data[4:]
    assert len(blob) == 264
    assert struct.unpack_from("<7I", blob, 0) == (28, 215, 0xFFFF0200, 5, 28, 0x100, 208)
    infos = [struct.unpack_from("<IHHHHII", blob, 28 + 20 * k) for k in range(5)]
    assert [(i[0], i[5]) for i in infos] == [(128, 132), (148, 132), (150, 152), (168, 172),
                                             (188, 192)]


@pytest.mark.parametrize("profile", ["vs_2_0", "vs_3_0"])
def test_vertex_inputs_in_parameter_order(profile):
    src = """float4 u;
    float4 main(float4 p : POSITION, float4 n : NORMAL, float2 t : TEXCOORD3) : POSITION
    { return p + u.x * float4(t, 0.5, 0.25) + (p.x < 0.5 ? n : p * 2); }"""
    program, table, _ = compile_hlsl(src, profile)
    # fxc: dcl_position v0, dcl_normal v1, dcl_texcoord3 v2; u c0
    assert [(i[1], i[2], i[3]) for i in program.inputs] == [(0, 0, 0), (1, 3, 0), (2, 5, 3)]
    assert (table["u"].index, table["u"].count) == (0, 1)


def test_texture_method_reads_through_a_combined_sampler():
    src = ("sampler s;\nTexture2D t;\nfloat4 main() : sv_target\n"
           "{\n    return t.Sample(s, float2(0.5, 0.5));\n}\n")
    program, table, _ = compile_hlsl(src, "ps_3_0")
    # fxc: one constant 's+t' at s0, class OBJECT, type TEXTURE2D, 1 row, 4 columns
    c = table["s+t"]
    assert (c.regset, c.index, c.count) == (3, 0, 1)
    assert (c.type.cls, c.type.type, c.type.rows, c.type.columns) == (4, 7, 1, 4)
    assert list(table) == ["s+t"]
    assert program.samplers == ((0, 2),)                    # dcl_2d s0


def test_partial_precision_flag_marks_pixel_shader_results():
    program, _, _ = compile_hlsl(BASIC, "ps_2_0", flags=0x20)
    code = [i for i in program.instructions if i.name not in ("dcl", "def")]
    assert code and all(i.dst.partial_precision for i in code)
    program, _, _ = compile_hlsl(BASIC, "ps_2_0")
    assert not any(i.dst.partial_precision for i in program.instructions if i.dst is not None)

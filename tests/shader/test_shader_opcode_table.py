"""Every opcode's availability per version, held against the Microsoft asm reference.

The lists below are transcribed from the per-version instruction pages ("Instructions -
vs_1_1" ... "ps_3_0 Instructions", and the ps_1_x table with its 1_1/1_2/1_3/1_4 columns),
with the doc's names mapped to the D3DSIO numbers of d3d9types.h: "if bool" and "if pred"
are both ``if`` (40), "if_comp" is ifc (41), "break_comp" breakc (45), "setp_comp" setp
(94), "callnz bool/pred" callnz (26), dcl_usage / dcl_samplerType dcl (31), texldb and
texldp are texld (66) with control bits, ps_1_4's texcrd is texcoord (64). The vs_1_1
page lists "exp" twice; its second row ("partial precision 2^x") is expp.
"""

from __future__ import annotations

import pytest

from pyd3d9.shader import opcodes as ops

#: D3DSIO_* numbers (d3d9types.h), by the doc's instruction names.
D3DSIO = {"nop": 0, "mov": 1, "add": 2, "sub": 3, "mad": 4, "mul": 5, "rcp": 6, "rsq": 7,
          "dp3": 8, "dp4": 9, "min": 10, "max": 11, "slt": 12, "sge": 13, "exp": 14, "log": 15,
          "lit": 16, "dst": 17, "lrp": 18, "frc": 19, "m4x4": 20, "m4x3": 21, "m3x4": 22,
          "m3x3": 23, "m3x2": 24, "call": 25, "callnz": 26, "loop": 27, "ret": 28,
          "endloop": 29, "label": 30, "dcl": 31, "pow": 32, "crs": 33, "sgn": 34, "abs": 35,
          "nrm": 36, "sincos": 37, "rep": 38, "endrep": 39, "if": 40, "if_comp": 41, "else": 42,
          "endif": 43, "break": 44, "break_comp": 45, "mova": 46, "defb": 47, "defi": 48,
          "texcoord": 64, "texcrd": 64, "texkill": 65, "tex": 66, "texld": 66, "texldb": 66,
          "texldp": 66, "texbem": 67, "texbeml": 68, "texreg2ar": 69, "texreg2gb": 70,
          "texm3x2pad": 71, "texm3x2tex": 72, "texm3x3pad": 73, "texm3x3tex": 74,
          "texm3x3spec": 76, "texm3x3vspec": 77, "expp": 78, "logp": 79, "cnd": 80, "def": 81,
          "texreg2rgb": 82, "texdp3tex": 83, "texm3x2depth": 84, "texdp3": 85, "texm3x3": 86,
          "texdepth": 87, "cmp": 88, "bem": 89, "dp2add": 90, "dsx": 91, "dsy": 92,
          "texldd": 93, "setp_comp": 94, "texldl": 95, "breakp": 96, "phase": 0xFFFD}

VS11 = ("add dcl def dp3 dp4 dst exp expp frc lit log logp m3x2 m3x3 m3x4 m4x3 m4x4 mad max "
        "min mov mul nop rcp rsq sge slt sub")
VS20 = VS11 + (" abs call callnz crs defb defi else endif endloop endrep if label loop lrp mova "
               "nrm pow rep ret sgn sincos")
VS2X = VS20 + " break break_comp breakp if_comp setp_comp"
VS30 = VS2X + " texldl"
PS11 = ("def add cnd dp3 lrp mad mov mul nop sub tex texbem texbeml texcoord texkill texm3x2pad "
        "texm3x2tex texm3x3pad texm3x3spec texm3x3tex texm3x3vspec texreg2ar texreg2gb")
PS12 = PS11 + " cmp dp4 texdp3 texdp3tex texm3x3 texreg2rgb"
PS13 = PS12 + " texm3x2depth"
PS14 = "def phase add bem cmp cnd dp3 dp4 lrp mad mov mul nop sub texcrd texdepth texkill texld"
PS20 = ("abs add cmp crs dcl def dp2add dp3 dp4 exp frc log lrp m3x2 m3x3 m3x4 m4x3 m4x4 mad max "
        "min mov mul nop nrm pow rcp rsq sincos sub texkill texld texldb texldp")
PS2X = PS20 + (" break break_comp breakp call callnz defb defi dsx dsy else endif endrep if "
               "if_comp label rep ret setp_comp texldd")
PS30 = PS2X + " endloop loop texldl"

DOCUMENTED = {("vs", (1, 1)): VS11, ("vs", (2, 0)): VS20, ("vs", (2, 1)): VS2X,
              ("vs", (3, 0)): VS30, ("ps", (1, 1)): PS11, ("ps", (1, 2)): PS12,
              ("ps", (1, 3)): PS13, ("ps", (1, 4)): PS14, ("ps", (2, 0)): PS20,
              ("ps", (2, 1)): PS2X, ("ps", (3, 0)): PS30}


@pytest.mark.parametrize("kind,version", sorted(DOCUMENTED))
def test_availability_matches_the_reference(kind, version):
    documented = {D3DSIO[name] for name in DOCUMENTED[(kind, version)].split()}
    table = {code for code, op in ops.OPCODES.items() if ops.available(op, kind, version)}
    assert table == documented, (f"{kind}_{version}: extra {sorted(table - documented)}, "
                                 f"missing {sorted(documented - table)}")


def test_the_table_has_every_documented_opcode_and_no_other():
    assert set(ops.OPCODES) == set(D3DSIO.values())


@pytest.mark.parametrize("kind,version,code,control,name", [
    ("ps", (1, 1), 66, 0, "tex"), ("ps", (1, 3), 64, 0, "texcoord"),
    ("ps", (1, 4), 64, 0, "texcrd"), ("ps", (1, 4), 66, 0, "texld"),
    ("ps", (2, 0), 66, 1, "texldp"), ("ps", (2, 0), 66, 2, "texldb"),
    ("vs", (2, 1), 41, 4, "if_lt"), ("ps", (3, 0), 45, 5, "break_ne"),
    ("vs", (3, 0), 94, 6, "setp_le"),
])
def test_version_spellings(kind, version, code, control, name):
    assert ops.opcode_name(ops.OPCODES[code], kind, version, control) == name


@pytest.mark.parametrize("kind,version,code,counts", [
    ("vs", (2, 0), 37, (True, 3)), ("vs", (3, 0), 37, (True, 1)),
    ("vs", (2, 0), 34, (True, 3)), ("vs", (3, 0), 34, (True, 1)),
    ("ps", (1, 1), 66, (True, 0)), ("ps", (1, 4), 66, (True, 1)), ("ps", (2, 0), 66, (True, 2)),
    ("ps", (1, 3), 64, (True, 0)), ("ps", (1, 4), 64, (True, 1)), ("ps", (3, 0), 93, (True, 4)),
    ("vs", (2, 0), 27, (False, 2)), ("ps", (2, 1), 26, (False, 2)),
])
def test_operand_counts(kind, version, code, counts):
    assert ops.operand_count(ops.OPCODES[code], kind, version) == counts


@pytest.mark.parametrize("kind,version,code,slots", [
    # from the instruction lists' "Instruction slots" column
    ("vs", (1, 1), 14, 10), ("vs", (1, 1), 19, 3), ("vs", (1, 1), 20, 4), ("vs", (2, 0), 16, 3),
    ("vs", (2, 0), 37, 8), ("vs", (2, 0), 26, 3), ("vs", (2, 0), 29, 2), ("vs", (2, 0), 36, 3),
    ("ps", (2, 0), 90, 2), ("ps", (2, 1), 91, 2), ("ps", (3, 0), 93, 3), ("ps", (1, 2), 88, 2),
    ("ps", (1, 4), 88, 1), ("ps", (1, 1), 68, 2), ("vs", (3, 0), 31, 0), ("ps", (2, 0), 81, 0),
])
def test_slot_costs(kind, version, code, slots):
    assert ops.slot_cost(ops.OPCODES[code], kind, version) == slots

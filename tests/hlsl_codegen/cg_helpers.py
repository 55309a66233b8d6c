"""Helpers of the HLSL code generation tests: compile with D3DXCompileShader, run the
bytecode with REF's interpreter (no device), with uniforms placed through the CTAB."""

from __future__ import annotations

import numpy as np

from d3dx import D3DXCompileShader
from d3dx.shader.constant_table import parse_ctab
from pyd3d9.ref.shader_vm import run_quad, run_vertex
from pyd3d9.shader import ShaderConstants, decode_program

F = np.float32
#: D3DDECLUSAGE numbers of the semantics the tests use.
USAGE = {"POSITION": 0, "BLENDWEIGHT": 1, "NORMAL": 3, "PSIZE": 4, "TEXCOORD": 5,
         "TANGENT": 6, "COLOR": 10, "FOG": 11}


def compile_hlsl(src, profile, entry="main", flags=0):
    """(Program, CTAB constants by name, code bytes) of a compiled shader."""
    code, _, _ = D3DXCompileShader(src, None, None, entry, profile, flags)
    data = code.GetBufferPointer()
    program = decode_program(np.frombuffer(data, "<u4"), profile[:2], "test")
    ctab = program.comment("CTAB")
    _, constants, _ = parse_ctab(ctab.data[4:])
    return program, {c.name: c for c in constants}, data


def split(sem: str):
    k = len(sem)
    while k and sem[k - 1].isdigit():
        k -= 1
    return sem[:k].upper(), int(sem[k:] or 0)


def input_register(program, sem: str):
    usage, index = split(sem)
    if program.kind == "ps" and program.version < (3, 0):
        return (3, index) if usage == "TEXCOORD" else (1, index)
    for t, i, u, ui, _ in program.inputs:
        if u == USAGE[usage] and ui == index:
            return (t, i)
    return None


def output_register(program, sem: str):
    usage, index = split(sem)
    if program.kind == "ps":
        return (9, 0) if usage == "DEPTH" else (8, index)
    if program.version >= (3, 0):
        for t, i, u, ui, _ in program.outputs:
            if u == USAGE[usage] and ui == index:
                return (t, i)
        return None
    return {"POSITION": (4, 0), "FOG": (4, 1), "PSIZE": (4, 2)}.get(usage) or (
        (5, index) if usage == "COLOR" else (6, index))


def constants(program, table, uniforms: dict) -> ShaderConstants:
    """Float registers holding `uniforms` (name -> scalar, vector or matrix rows) where the
    CTAB says they are, plus the program's own defs."""
    regs = np.zeros((256, 4), np.float64)
    for name, value in uniforms.items():
        c = table.get(name)
        if c is None:                       # not read by the program: not in the CTAB
            continue
        t = c.type
        v = np.asarray(value, np.float64)
        if t.cls == 3:                          # MATRIX_COLUMNS: register j = column j
            m = v.reshape(t.rows, t.columns)
            for j in range(min(t.columns, c.count)):
                regs[c.index + j, :t.rows] = m[:, j]
        elif t.cls == 2:                        # MATRIX_ROWS
            m = v.reshape(t.rows, t.columns)
            for r in range(min(t.rows, c.count)):
                regs[c.index + r, :t.columns] = m[r]
        else:
            flat = v.reshape(-1, t.columns) if v.ndim else v.reshape(1, 1)
            for k in range(min(len(flat), c.count)):
                regs[c.index + k, :flat.shape[1]] = flat[k]
    return ShaderConstants(f=[tuple(r) for r in regs])


def _vec4(v):
    v = [float(x) for x in np.atleast_1d(np.asarray(v, np.float64))]
    return tuple(v + [0.0] * (4 - len(v))) if len(v) < 4 else tuple(v)


def run_vs(src, profile="vs_2_0", inputs=None, uniforms=None, entry="main", flags=0):
    """Outputs by semantic (4 float64) of the vertex shader run on `inputs` (semantic ->
    values)."""
    program, table, _ = compile_hlsl(src, profile, entry, flags)
    regs = {}
    for sem, v in (inputs or {}).items():
        r = input_register(program, sem)
        if r is not None:
            regs[r] = _vec4(v)
    out = run_vertex(program, regs, constants(program, table, uniforms or {}))
    return _Outputs(program, out)


class _Outputs:
    def __init__(self, program, regs):
        self.program, self.regs = program, regs

    def __getitem__(self, sem):
        return np.array(self.regs[output_register(self.program, sem)], np.float64)


def run_ps(src, profile="ps_2_0", inputs=None, uniforms=None, entry="main", flags=0,
           sample=None, quad_inputs=None):
    """Pixel 0's outputs (and the kill flags) of the pixel shader; `quad_inputs` gives four
    pixels' inputs instead of one set repeated."""
    program, table, _ = compile_hlsl(src, profile, entry, flags)
    pixels = quad_inputs or [inputs or {}] * 4
    lanes = []
    for px in pixels:
        regs = {}
        for sem, v in px.items():
            r = input_register(program, sem)
            if r is not None:
                regs[r] = _vec4(v)
        lanes.append(regs)
    res = run_quad(program, lanes, constants(program, table, uniforms or {}), sample)
    return _PsResult(program, res)


class _PsResult:
    def __init__(self, program, res):
        self.program, self.res = program, res
        self.killed = res.killed

    def __getitem__(self, sem):
        return self.pixel(0, sem)

    def pixel(self, k, sem):
        return np.array(self.res.outputs[k][output_register(self.program, sem)], np.float64)

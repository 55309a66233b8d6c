"""Helpers of the REF shader interpreter tests: assemble text, run it, read registers."""

from __future__ import annotations

import numpy as np

from d3dx import D3DXAssembleShader
from pyd3d9.shader import ShaderConstants
from pyd3d9.ref.shader_vm import run_quad, run_vertex
from pyd3d9.shader import decode_program

F = np.float32


def program(text: str):
    """Assemble `text` with D3DXAssembleShader and decode it as the runtime does."""
    code, _ = D3DXAssembleShader(text, None, None, 0)
    kind = "vs" if text.lstrip().startswith("vs") else "ps"
    return decode_program(np.frombuffer(code.GetBufferPointer(), "<u4"), kind, "test")


def vs(body: str, inputs=None, f=(), i=(), b=(), version="vs_3_0", sample=None):
    """Run a vertex shader (dcl of v0..v3 and o0..o3 added for vs_3_0); its output dict."""
    head = version + "\n"
    if version == "vs_3_0":
        head += "".join(f"dcl_texcoord{k} v{k}\n" for k in range(4))
        head += "dcl_position o0\n" + "".join(f"dcl_texcoord{k} o{k + 1}\n" for k in range(3))
    else:
        head += "".join(f"dcl_texcoord{k} v{k}\n" for k in range(4))
    p = program(head + body)
    ins = {(1, k): v for k, v in (inputs or {}).items()}
    return run_vertex(p, ins, ShaderConstants(f=f, i=i, b=b), sample)


def o(outputs, index=0):
    """An output register o# of vs_3_0 as a tuple of Python floats."""
    return tuple(float(x) for x in outputs[(6, index)])


def bits(values):
    """float32 bit patterns of a vector (to compare NaN, -0 and inf exactly)."""
    return tuple(int(np.array(x, np.float32).view(np.uint32)) for x in values)


def quad(body: str, inputs, f=(), i=(), b=(), sample=None, version="ps_3_0", decls=""):
    """Run a pixel shader on a quad; `inputs` is four dicts v# index -> 4 floats."""
    head = version + "\n"
    if version == "ps_3_0":
        head += "".join(f"dcl_texcoord{k} v{k}\n" for k in range(4))
    p = program(head + decls + body)
    ins = [{(1, k): v for k, v in lane.items()} for lane in inputs]
    return run_quad(p, ins, ShaderConstants(f=f, i=i, b=b), sample)


class Sampler:
    """A sampler callback that records its calls and returns the coordinate as the colour
    (or `colour(stage, coord)` when given), so that a test sees what an instruction sampled."""

    def __init__(self, colour=None):
        self.calls = []
        self.colour = colour

    def __call__(self, stage, coord, ddx, ddy, bias, lod):
        self.calls.append((stage, coord, ddx, ddy, bias, lod))
        return coord if self.colour is None else self.colour(stage, coord)

    def coords(self, stage):
        """Per call on `stage`, the coordinate as a tuple of Python floats."""
        return [tuple(float(x) for x in c[1]) for c in self.calls if c[0] == stage]


def ps1x(text: str, inputs, f=(), stages=(), sample=None):
    """Run a ps_1_x program on a quad. `inputs` is one dict for all four pixels or four
    dicts, each mapping (type, index) -> 4 floats ((1, k) v#k, (3, k) coordinate set k)."""
    lanes = [inputs] * 4 if isinstance(inputs, dict) else list(inputs)
    return run_quad(program(text), lanes, ShaderConstants(f=f), sample, stages)


def r0(result, lane=0):
    """Pixel `lane`'s colour output (r0) as a tuple of Python floats."""
    return tuple(float(x) for x in result.outputs[lane][(8, 0)])

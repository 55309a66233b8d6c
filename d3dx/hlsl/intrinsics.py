"""The SM1-3 intrinsic functions and their signatures.

A signature is written as fxc lists it in its X3013 message ("Possible intrinsic functions
are:"), with template parameters:

    T   any float numeric shape (scalar, vector, matrix); int and bool arguments become float
    N   any numeric shape, base type kept (abs, min, max, clamp, sign)
    V   a scalar or vector, float
    M   a matrix, float (determinant: square); a scalar counts as a 1x1 matrix
    S   the scalar of the template's base (dot, length, distance)
    B   bool with the template's shape;  I  int with the template's shape
    MT  the transposed template (transpose)
    others are fixed types: float, float2..float4, int4, sampler1D..samplerCUBE, void

All template parameters of one call share one shape: the elementwise combination of their
arguments (warning X3206 `'name': implicit truncation of vector type` when it shortens one).
`mul` has its own rule (see checker).  `out` parameters carry fxc's names (`out float s`).
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["IntrinsicSignature", "INTRINSICS", "signatures"]


@dataclass(frozen=True)
class IntrinsicSignature:
    name: str
    ret: str
    params: tuple[tuple[str, str | None, bool], ...]   # (type spec, out-name or None, is_out)

    def listing(self) -> str:
        """The line fxc prints for this signature: templates shown as `float`, vector ones as
    `floatM` (fxc's `refract(floatM, floatM, float)`)."""
        def one(p):
            spec, pname, is_out = p
            shown = {"T": "float", "N": "float", "V": "floatM", "M": "float", "S": "float",
                     "B": "bool", "I": "int", "MT": "float"}.get(spec, spec)
            return f"out {shown} {pname}" if is_out else shown
        return f"{self.name}({', '.join(one(p) for p in self.params)})"


def _sig(text: str) -> IntrinsicSignature:
    """`ret name(spec, out spec n, ...)`."""
    head, args = text.split("(", 1)
    ret, name = head.split()
    params = []
    for a in args.rstrip(")").split(","):
        a = a.strip()
        if not a:
            continue
        parts = a.split()
        if parts[0] == "out":
            params.append((parts[1], parts[2], True))
        else:
            params.append((parts[0], None, False))
    return IntrinsicSignature(name, ret, tuple(params))


_TABLE = """
N abs(N)
T acos(T)
bool all(N)
bool any(N)
T asin(T)
T atan(T)
T atan2(T, T)
T ceil(T)
N clamp(N, N, N)
void clip(T)
T cos(T)
T cosh(T)
float3 cross(float3, float3)
int4 D3DCOLORtoUBYTE4(float4)
T ddx(T)
T ddy(T)
T degrees(T)
S determinant(M)
S distance(V, V)
S dot(V, V)
V dst(V, V)
T exp(T)
T exp2(T)
V faceforward(V, V, V)
T floor(T)
T fmod(T, T)
T frac(T)
T frexp(T, out T exp)
T fwidth(T)
B isfinite(T)
B isinf(T)
B isnan(T)
T ldexp(T, T)
S length(V)
T lerp(T, T, T)
float4 lit(float, float, float)
T log(T)
T mad(T, T, T)
T log10(T)
T log2(T)
N max(N, N)
N min(N, N)
T modf(T, out T ip)
float noise(V)
V normalize(V)
T pow(T, T)
T radians(T)
V reflect(V, V)
V refract(V, V, S)
T round(T)
T rsqrt(T)
T saturate(T)
I sign(N)
T sin(T)
void sincos(T, out T s, out T c)
T sinh(T)
T smoothstep(T, T, T)
T sqrt(T)
T step(T, T)
T tan(T)
T tanh(T)
MT transpose(M)
T trunc(T)
float4 tex1D(sampler1D, float)
float4 tex1D(sampler1D, float, float, float)
float4 tex1Dbias(sampler1D, float4)
float4 tex1Dgrad(sampler1D, float, float, float)
float4 tex1Dlod(sampler1D, float4)
float4 tex1Dproj(sampler1D, float4)
float4 tex2D(sampler2D, float2)
float4 tex2D(sampler2D, float2, float2, float2)
float4 tex2Dbias(sampler2D, float4)
float4 tex2Dgrad(sampler2D, float2, float2, float2)
float4 tex2Dlod(sampler2D, float4)
float4 tex2Dproj(sampler2D, float4)
float4 tex3D(sampler3D, float3)
float4 tex3D(sampler3D, float3, float3, float3)
float4 tex3Dbias(sampler3D, float4)
float4 tex3Dgrad(sampler3D, float3, float3, float3)
float4 tex3Dlod(sampler3D, float4)
float4 tex3Dproj(sampler3D, float4)
float4 texCUBE(samplerCUBE, float3)
float4 texCUBE(samplerCUBE, float3, float3, float3)
float4 texCUBEbias(samplerCUBE, float4)
float4 texCUBEgrad(samplerCUBE, float3, float3, float3)
float4 texCUBElod(samplerCUBE, float4)
float4 texCUBEproj(samplerCUBE, float4)
"""

#: name -> signatures, in the order fxc lists them; `mul` is handled by the checker.
INTRINSICS: dict[str, tuple[IntrinsicSignature, ...]] = {}
for _line in _TABLE.strip().splitlines():
    _s = _sig(_line)
    INTRINSICS[_s.name] = INTRINSICS.get(_s.name, ()) + (_s,)
INTRINSICS["mul"] = (_sig("T mul(T, T)"),)


def signatures(name: str) -> tuple[IntrinsicSignature, ...]:
    """The signatures of intrinsic `name` (empty for a name that is not one)."""
    return INTRINSICS.get(name, ())

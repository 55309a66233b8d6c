"""Shared helpers of the device-side runtime tests (a uniquely named module, importable from
the test files because pytest puts this directory on sys.path)."""

from __future__ import annotations

from pyd3d9.constants import D3DFMT_A8R8G8B8, D3DFMT_D24S8, D3DSWAPEFFECT_DISCARD
from pyd3d9.structs import D3DPRESENT_PARAMETERS


def present_params(**overrides) -> D3DPRESENT_PARAMETERS:
    """Windowed 64×48 A8R8G8B8, lockable back buffer, D24S8 auto depth (overridable)."""
    fields = dict(BackBufferWidth=64, BackBufferHeight=48, BackBufferFormat=D3DFMT_A8R8G8B8,
                  BackBufferCount=1, SwapEffect=D3DSWAPEFFECT_DISCARD, Windowed=1,
                  EnableAutoDepthStencil=1, AutoDepthStencilFormat=D3DFMT_D24S8, Flags=1)
    fields.update(overrides)
    return D3DPRESENT_PARAMETERS(**fields)


def capture_packets(device) -> list:
    """The draw packets the device's backend receives from now on (each draw still runs)."""
    packets = []
    backend = device._backend
    real = backend.draw

    def draw(packet, defer=False):
        packets.append(packet)
        return real(packet, defer=defer)
    backend.draw = draw
    return packets

"""Texture palettes of IDirect3DDevice9: SetPaletteEntries / GetPaletteEntries and the
current palette that P8 / A8P8 textures are read through.

D3D9's rules (SDK documentation "Texture Palettes" and SetPaletteEntries):
- the device has up to 65,536 palettes, numbered 0-0xFFFF (a larger number is INVALIDCALL);
  each has 256 PALETTEENTRY (peRed, peGreen, peBlue, peFlags), peFlags being the alpha;
- every entry of a palette never set is 0xFFFFFFFF; the current palette starts at 0;
- without D3DPTEXTURECAPS_ALPHAPALETTE every entry given must have peFlags 0xFF, else the
  call is INVALIDCALL and the palette keeps its entries (the pyd3d9 devices do not report
  the cap, so their palettes are opaque);
- one palette is current for all texture stages (SetCurrentTexturePalette); NULL entries or
  a NULL out-pointer are INVALIDCALL.
Palettes are not captured by state blocks and the calls are not recorded (they write the
device directly); Reset restores the defaults with the rest of the device state.

Python form: pEntries is a sequence of 256 PALETTEENTRY, anything numpy reads as a
``(256, 4)`` array of integers 0-255, or a buffer of 1024 bytes (r, g, b, flags per entry);
GetPaletteEntries returns a list of 256 PALETTEENTRY.

Depends on (other mixins of IDirect3DDevice9): `_state` (device_targets), `_write`
(state_routing), `_caps` (device9).
"""

from __future__ import annotations

import numpy as np

from ..com import ComMeta
from ..constants import D3DPTEXTURECAPS_ALPHAPALETTE
from ..errors import D3D_OK, InvalidCallError
from ..memory import user_bytes
from ..state import DEFAULT_PALETTE
from ..structs import PALETTEENTRY
from .device_states import dword_arg

__all__ = ["DevicePalettesMixin", "palette_entries"]

_LAST_PALETTE = 0xFFFF


def palette_entries(where: str, entries) -> np.ndarray:
    """`entries` (the Python forms of the module docstring) as a read-only (256, 4) uint8
    array; INVALIDCALL naming what is wrong otherwise."""
    if entries is None:
        raise InvalidCallError(f"{where}: pEntries is NULL")
    if isinstance(entries, (bytes, bytearray, memoryview)):
        raw = user_bytes(where, "pEntries", entries)
        if raw.size != 1024:
            raise InvalidCallError(f"{where}: pEntries holds {raw.size} bytes; a palette is 256 "
                                   f"PALETTEENTRY of 4 bytes (1024)")
        table = raw.reshape(256, 4).copy()
    else:
        try:
            rows = [(e.peRed, e.peGreen, e.peBlue, e.peFlags) if isinstance(e, PALETTEENTRY) else e
                    for e in entries]
            table = np.asarray(rows)
        except (TypeError, ValueError):
            raise InvalidCallError(f"{where}: pEntries must be 256 PALETTEENTRY, a (256, 4) array "
                                   f"of bytes or 1024 bytes, got {type(entries).__name__}") from None
        if table.shape != (256, 4) or table.dtype.kind not in "iu" \
                or table.min() < 0 or table.max() > 255:
            raise InvalidCallError(f"{where}: pEntries must be 256 entries of four integers 0-255 "
                                   f"(PALETTEENTRY), got shape {table.shape} of {table.dtype}")
        table = table.astype(np.uint8)
    table.flags.writeable = False
    return table


class DevicePalettesMixin(metaclass=ComMeta):
    """Texture palettes of IDirect3DDevice9 (see the module docstring)."""

    def _palette_number(self, where: str, PaletteNumber) -> int:
        n = dword_arg(where, "PaletteNumber", PaletteNumber)
        if n > _LAST_PALETTE:
            raise InvalidCallError(f"{where}: PaletteNumber {n} is above the last palette "
                                   f"(0x{_LAST_PALETTE:X})")
        return n

    def SetPaletteEntries(self, PaletteNumber, pEntries):
        """Set the 256 entries of a texture palette.

        HRESULT SetPaletteEntries(UINT PaletteNumber, CONST PALETTEENTRY* pEntries);

        Python: pEntries is 256 PALETTEENTRY, a (256, 4) array of bytes or 1024 bytes.
        Returns D3D_OK.

        Without D3DPTEXTURECAPS_ALPHAPALETTE every peFlags (alpha) must be 0xFF.
        """
        where = "SetPaletteEntries"
        n = self._palette_number(where, PaletteNumber)
        table = palette_entries(where, pEntries)
        if not self._caps.TextureCaps & D3DPTEXTURECAPS_ALPHAPALETTE:
            translucent = np.flatnonzero(table[:, 3] != 0xFF)
            if translucent.size:
                raise InvalidCallError(f"{where}: entry {translucent[0]} has peFlags (alpha) "
                                       f"0x{table[translucent[0], 3]:02X}; without "
                                       f"D3DPTEXTURECAPS_ALPHAPALETTE every entry must be 0xFF")
        self._write("palette", n, table)
        return D3D_OK

    def GetPaletteEntries(self, PaletteNumber):
        """Get the 256 entries of a texture palette.

        HRESULT GetPaletteEntries(UINT PaletteNumber, PALETTEENTRY* pEntries);

        Python: the out-array pEntries is the return value, a list of 256 PALETTEENTRY (all
        0xFF for a palette never set).
        """
        n = self._palette_number("GetPaletteEntries", PaletteNumber)
        table = self._r_palette(n)
        return [PALETTEENTRY(*map(int, row)) for row in table]

    def SetCurrentTexturePalette(self, PaletteNumber):
        """Select the palette that palettized textures are read through.

        HRESULT SetCurrentTexturePalette(UINT PaletteNumber);

        Python: returns D3D_OK.
        """
        n = self._palette_number("SetCurrentTexturePalette", PaletteNumber)
        self._write("current_palette", 0, n)
        return D3D_OK

    def GetCurrentTexturePalette(self):
        """Get the number of the current texture palette.

        HRESULT GetCurrentTexturePalette(UINT* PaletteNumber);

        Python: the out-parameter PaletteNumber is the return value (0 on a new device).
        """
        return self._state.current_palette

    def _w_palette(self, n, table):
        self._state.palettes[n] = table

    def _r_palette(self, n):
        return self._state.palettes.get(n, DEFAULT_PALETTE)

    def _w_current_palette(self, _key, n):
        self._state.current_palette = n

    def _r_current_palette(self, _key):
        return self._state.current_palette

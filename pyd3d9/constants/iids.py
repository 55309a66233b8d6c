"""The interface IDs (IIDs) of d3d9.h, as ``uuid.UUID`` constants.

C code asks ``QueryInterface(&IID_IDirect3DTexture9, ...)``; Python code written from C
should be able to pass the same GUID, so each IID is defined under its C name with its
header value. ``INTERFACE_NAMES`` maps an IID to the bare interface name, which is how
pyd3d9's COM classes list the interfaces they implement (``IUnknown._interfaces``).

The 9Ex IIDs are listed too so that a query for them is recognised (and answered with
E_NOINTERFACE: pyd3d9 implements no 9Ex interface) rather than treated as an unknown GUID.
"""

from __future__ import annotations

import uuid

IID_IUnknown = uuid.UUID("00000000-0000-0000-C000-000000000046")
IID_IDirect3D9 = uuid.UUID("81BDCBCA-64D4-426D-AE8D-AD0147F4275C")
IID_IDirect3DDevice9 = uuid.UUID("D0223B96-BF7A-43FD-92BD-A43B0D82B9EB")
IID_IDirect3DResource9 = uuid.UUID("05EEC05D-8F7D-4362-B999-D1BAF357C704")
IID_IDirect3DBaseTexture9 = uuid.UUID("580CA87E-1D3C-4D54-991D-B7D3E3C298CE")
IID_IDirect3DTexture9 = uuid.UUID("85C31227-3DE5-4F00-9B3A-F11AC38C18B5")
IID_IDirect3DCubeTexture9 = uuid.UUID("FFF32F81-D953-473A-9223-93D652ABA93F")
IID_IDirect3DVolumeTexture9 = uuid.UUID("2518526C-E789-4111-A7B9-47EF328D13E6")
IID_IDirect3DVertexBuffer9 = uuid.UUID("B64BB1B5-FD70-4DF6-BF91-19D0A12455E3")
IID_IDirect3DIndexBuffer9 = uuid.UUID("7C9DD65E-D3F7-4529-ACEE-785830ACDE35")
IID_IDirect3DSurface9 = uuid.UUID("0CFBAF3A-9FF6-429A-99B3-A2796AF8B89B")
IID_IDirect3DVolume9 = uuid.UUID("24F416E6-1F67-4AA7-B88E-D33F6F3128A1")
IID_IDirect3DSwapChain9 = uuid.UUID("794950F2-ADFC-458A-905E-10A10B0B503B")
IID_IDirect3DVertexDeclaration9 = uuid.UUID("DD13C59C-36FA-4098-A8FB-C7ED39DC8546")
IID_IDirect3DVertexShader9 = uuid.UUID("EFC5557E-6265-4613-8A94-43857889EB36")
IID_IDirect3DPixelShader9 = uuid.UUID("6D3BDBDC-5B02-4415-B852-CE5E8BCCB289")
IID_IDirect3DStateBlock9 = uuid.UUID("B07C4FE5-310D-4BA8-A23C-4F0F206F218B")
IID_IDirect3DQuery9 = uuid.UUID("D9771460-A695-4F26-BBD3-27B840B541CC")
IID_IDirect3D9Ex = uuid.UUID("02177241-69FC-400C-8FF1-93A44DF6861D")
IID_IDirect3DDevice9Ex = uuid.UUID("B18B10CE-2649-405A-870F-95F777D4313A")
IID_IDirect3DSwapChain9Ex = uuid.UUID("91886CAF-1C3D-4D2E-A0AB-3E4C7D8D3303")

_IID_NAMES = [name for name in tuple(globals()) if name.startswith("IID_")]

INTERFACE_NAMES: dict[uuid.UUID, str] = {globals()[name]: name[4:] for name in _IID_NAMES}
"""IID → interface name ("IDirect3DTexture9"), the spelling of ``IUnknown._interfaces``."""

__all__ = _IID_NAMES + ["INTERFACE_NAMES"]

"""Creation and copy calls of IDirect3DDevice9, delegating to the resource modules.

Each Create* keeps the C parameter list including `pSharedHandle`, which must be None
(shared resources are Direct3D 9Ex; spec §1): anything else is INVALIDCALL. The objects are
made by the resource modules' factory functions (they validate with D3D9's rules) and come
back at refcount 1, each adding 1 to the device's count.

CreateQuery follows C's "NULL ppQuery tests support": `CreateQuery(Type)` returns the new
query (NOTAVAILABLE raises), while `CreateQuery(Type, None)` creates nothing and *returns*
D3D_OK or D3DERR_NOTAVAILABLE, like the capability probes (DESIGN §3).

Depends on (other mixins of IDirect3DDevice9): `_in_scene`, `_lost` (device_targets);
`_caps` (device9).
"""

from __future__ import annotations

from ..com import ComMeta, IUnknown
from ..errors import (D3D_OK, D3DERR_NOTAVAILABLE, InvalidCallError, NotAvailableError,
                      NotImplementedD3DError)
from .device_states import dword_arg
from .query9 import QUERY_DATA_SIZES, IDirect3DQuery9

__all__ = ["DeviceCreateMixin"]

_OUT = object()   # "ppQuery was given" (the default): return the object


def _no_shared_handle(where: str, pSharedHandle) -> None:
    if pSharedHandle is not None:
        raise InvalidCallError(f"{where}: pSharedHandle must be NULL (shared resources are "
                               f"Direct3D 9Ex only)")


def _same_device(device, where: str, **objects) -> None:
    """Copies only work between objects of the calling device: one made by another device is
    INVALIDCALL (type and NULL checks are the copy functions' job)."""
    for name, obj in objects.items():
        if isinstance(obj, IUnknown) and not obj._freed and getattr(obj, "_device", None) is not device:
            raise InvalidCallError(f"{where}: {name} belongs to another device")


class DeviceCreateMixin(metaclass=ComMeta):
    """Resource creation, copies and queries of IDirect3DDevice9."""

    def CreateTexture(self, Width, Height, Levels, Usage, Format, Pool, pSharedHandle=None):
        """Create a 2D texture.

        HRESULT CreateTexture(UINT Width, UINT Height, UINT Levels, DWORD Usage, D3DFORMAT Format,
            D3DPOOL Pool, IDirect3DTexture9** ppTexture, HANDLE* pSharedHandle);

        Python: the out-parameter ppTexture is the return value (refcount 1); pSharedHandle must be
        None.
        """
        from .texture9 import create_texture
        _no_shared_handle("CreateTexture", pSharedHandle)
        return create_texture(self, Width, Height, Levels, Usage, Format, Pool)

    def CreateVolumeTexture(self, Width, Height, Depth, Levels, Usage, Format, Pool,
                            pSharedHandle=None):
        """Create a volume (3D) texture.

        HRESULT CreateVolumeTexture(UINT Width, UINT Height, UINT Depth, UINT Levels, DWORD Usage,
            D3DFORMAT Format, D3DPOOL Pool, IDirect3DVolumeTexture9** ppVolumeTexture,
            HANDLE* pSharedHandle);

        Python: the out-parameter ppVolumeTexture is the return value (refcount 1); pSharedHandle
        must be None.
        """
        from .volumetexture9 import create_volume_texture
        _no_shared_handle("CreateVolumeTexture", pSharedHandle)
        return create_volume_texture(self, Width, Height, Depth, Levels, Usage, Format, Pool)

    def CreateCubeTexture(self, EdgeLength, Levels, Usage, Format, Pool, pSharedHandle=None):
        """Create a cube texture.

        HRESULT CreateCubeTexture(UINT EdgeLength, UINT Levels, DWORD Usage, D3DFORMAT Format,
            D3DPOOL Pool, IDirect3DCubeTexture9** ppCubeTexture, HANDLE* pSharedHandle);

        Python: the out-parameter ppCubeTexture is the return value (refcount 1); pSharedHandle
        must be None.
        """
        from .texture9 import create_cube_texture
        _no_shared_handle("CreateCubeTexture", pSharedHandle)
        return create_cube_texture(self, EdgeLength, Levels, Usage, Format, Pool)

    def CreateVertexBuffer(self, Length, Usage, FVF, Pool, pSharedHandle=None):
        """Create a vertex buffer.

        HRESULT CreateVertexBuffer(UINT Length, DWORD Usage, DWORD FVF, D3DPOOL Pool,
            IDirect3DVertexBuffer9** ppVertexBuffer, HANDLE* pSharedHandle);

        Python: the out-parameter ppVertexBuffer is the return value (refcount 1); pSharedHandle
        must be None.
        """
        from .buffer9 import create_vertex_buffer
        _no_shared_handle("CreateVertexBuffer", pSharedHandle)
        return create_vertex_buffer(self, Length, Usage, FVF, Pool)

    def CreateIndexBuffer(self, Length, Usage, Format, Pool, pSharedHandle=None):
        """Create an index buffer.

        HRESULT CreateIndexBuffer(UINT Length, DWORD Usage, D3DFORMAT Format, D3DPOOL Pool,
            IDirect3DIndexBuffer9** ppIndexBuffer, HANDLE* pSharedHandle);

        Python: the out-parameter ppIndexBuffer is the return value (refcount 1); pSharedHandle
        must be None.
        """
        from .buffer9 import create_index_buffer
        _no_shared_handle("CreateIndexBuffer", pSharedHandle)
        return create_index_buffer(self, Length, Usage, Format, Pool)

    def CreateRenderTarget(self, Width, Height, Format, MultiSample, MultisampleQuality, Lockable,
                           pSharedHandle=None):
        """Create a render-target surface.

        HRESULT CreateRenderTarget(UINT Width, UINT Height, D3DFORMAT Format,
            D3DMULTISAMPLE_TYPE MultiSample, DWORD MultisampleQuality, BOOL Lockable,
            IDirect3DSurface9** ppSurface, HANDLE* pSharedHandle);

        Python: the out-parameter ppSurface is the return value (refcount 1); pSharedHandle must be
        None.
        """
        from .surface9 import create_render_target
        _no_shared_handle("CreateRenderTarget", pSharedHandle)
        return create_render_target(self, Width, Height, Format, MultiSample, MultisampleQuality,
                                    Lockable)

    def CreateDepthStencilSurface(self, Width, Height, Format, MultiSample, MultisampleQuality,
                                  Discard, pSharedHandle=None):
        """Create a depth-stencil surface.

        HRESULT CreateDepthStencilSurface(UINT Width, UINT Height, D3DFORMAT Format,
            D3DMULTISAMPLE_TYPE MultiSample, DWORD MultisampleQuality, BOOL Discard,
            IDirect3DSurface9** ppSurface, HANDLE* pSharedHandle);

        Python: the out-parameter ppSurface is the return value (refcount 1); pSharedHandle must be
        None.
        """
        from .surface9 import create_depth_stencil_surface
        _no_shared_handle("CreateDepthStencilSurface", pSharedHandle)
        return create_depth_stencil_surface(self, Width, Height, Format, MultiSample,
                                            MultisampleQuality, Discard)

    def CreateOffscreenPlainSurface(self, Width, Height, Format, Pool, pSharedHandle=None):
        """Create an off-screen plain surface (not a render target, not a texture level).

        HRESULT CreateOffscreenPlainSurface(UINT Width, UINT Height, D3DFORMAT Format,
            D3DPOOL Pool, IDirect3DSurface9** ppSurface, HANDLE* pSharedHandle);

        Python: the out-parameter ppSurface is the return value (refcount 1); pSharedHandle must be
        None.
        """
        from .surface9 import create_offscreen_plain_surface
        _no_shared_handle("CreateOffscreenPlainSurface", pSharedHandle)
        return create_offscreen_plain_surface(self, Width, Height, Format, Pool)

    def CreateVertexDeclaration(self, pVertexElements):
        """Create a vertex declaration from an element list.

        HRESULT CreateVertexDeclaration(CONST D3DVERTEXELEMENT9* pVertexElements,
            IDirect3DVertexDeclaration9** ppDecl);

        Python: pVertexElements is a sequence of D3DVERTEXELEMENT9 ending with D3DDECL_END(); the
        out-parameter ppDecl is the return value (refcount 1).
        """
        from .vertexdeclaration9 import create_vertex_declaration
        return create_vertex_declaration(self, pVertexElements)

    def CreateVertexShader(self, pFunction):
        """Create a vertex shader from its bytecode tokens.

        HRESULT CreateVertexShader(CONST DWORD* pFunction, IDirect3DVertexShader9** ppShader);

        Python: pFunction is bytes (e.g. an ID3DXBuffer's GetBufferPointer()), a uint32 array or a
        sequence of DWORD tokens; the out-parameter ppShader is the return value (refcount 1).
        """
        from .shader9 import create_vertex_shader
        return create_vertex_shader(self, pFunction)

    def CreatePixelShader(self, pFunction):
        """Create a pixel shader from its bytecode tokens.

        HRESULT CreatePixelShader(CONST DWORD* pFunction, IDirect3DPixelShader9** ppShader);

        Python: pFunction is bytes, a uint32 array or a sequence of DWORD tokens; the out-parameter
        ppShader is the return value (refcount 1).
        """
        from .shader9 import create_pixel_shader
        return create_pixel_shader(self, pFunction)

    def CreateQuery(self, Type, ppQuery=_OUT):
        """Create a query, or test whether a query type is supported.

        HRESULT CreateQuery(D3DQUERYTYPE Type, IDirect3DQuery9** ppQuery);

        Python: omit ppQuery to get the query (the return value, refcount 1); pass None (NULL) to
        test support, which returns D3D_OK or D3DERR_NOTAVAILABLE instead of raising.

        EVENT, OCCLUSION, TIMESTAMP, TIMESTAMPDISJOINT and TIMESTAMPFREQ are available; the
        other D3DQUERYTYPEs (4-6, 13-18) are NOTAVAILABLE. See the module docstring for the
        `CreateQuery(Type, None)` support test.
        """
        qtype = dword_arg("CreateQuery", "Type", Type)
        if qtype not in QUERY_DATA_SIZES:
            if ppQuery is None:
                return D3DERR_NOTAVAILABLE
            raise NotAvailableError(f"CreateQuery: query type {qtype} is not available (EVENT 8, "
                                    f"OCCLUSION 9, TIMESTAMP 10, TIMESTAMPDISJOINT 11 and "
                                    f"TIMESTAMPFREQ 12 are)")
        if ppQuery is None:
            return D3D_OK
        if ppQuery is not _OUT:
            raise InvalidCallError("CreateQuery: ppQuery is an out-parameter; omit it to get the "
                                   "query, or pass None to test support")
        return IDirect3DQuery9(self, qtype)

    # -- copies ----------------------------------------------------------------------------------
    def UpdateSurface(self, pSourceSurface, pSourceRect, pDestinationSurface, pDestPoint):
        """Copy a rectangle of a SYSTEMMEM surface to a DEFAULT-pool surface.

        HRESULT UpdateSurface(IDirect3DSurface9* pSourceSurface, CONST RECT* pSourceRect,
            IDirect3DSurface9* pDestinationSurface, CONST POINT* pDestPoint);

        Python: pSourceRect None is the whole surface, pDestPoint None is (0, 0). Returns D3D_OK.
        """
        from .blit import update_surface
        _same_device(self, "UpdateSurface", pSourceSurface=pSourceSurface,
                     pDestinationSurface=pDestinationSurface)
        if self._lost:
            return D3D_OK
        return update_surface(pSourceSurface, pSourceRect, pDestinationSurface, pDestPoint)

    def UpdateTexture(self, pSourceTexture, pDestinationTexture):
        """Copy the levels of a SYSTEMMEM texture to a DEFAULT-pool texture.

        HRESULT UpdateTexture(IDirect3DBaseTexture9* pSourceTexture,
            IDirect3DBaseTexture9* pDestinationTexture);

        Python: returns D3D_OK.
        """
        from .blit import update_texture
        _same_device(self, "UpdateTexture", pSourceTexture=pSourceTexture,
                     pDestinationTexture=pDestinationTexture)
        if self._lost:
            return D3D_OK
        return update_texture(pSourceTexture, pDestinationTexture)

    def GetRenderTargetData(self, pRenderTarget, pDestSurface):
        """Copy a render target into a SYSTEMMEM surface of the same size and format.

        HRESULT GetRenderTargetData(IDirect3DSurface9* pRenderTarget,
            IDirect3DSurface9* pDestSurface);

        Python: returns D3D_OK.
        """
        from .blit import get_render_target_data
        _same_device(self, "GetRenderTargetData", pRenderTarget=pRenderTarget,
                     pDestSurface=pDestSurface)
        if self._lost:
            return D3D_OK
        return get_render_target_data(pRenderTarget, pDestSurface)

    def StretchRect(self, pSourceSurface, pSourceRect, pDestSurface, pDestRect, Filter):
        """Copy a rectangle between DEFAULT-pool surfaces, scaling with a filter.

        HRESULT StretchRect(IDirect3DSurface9* pSourceSurface, CONST RECT* pSourceRect,
            IDirect3DSurface9* pDestSurface, CONST RECT* pDestRect, D3DTEXTUREFILTERTYPE Filter);

        Python: a rect None is the whole surface. Returns D3D_OK.
        """
        from .blit import stretch_rect
        _same_device(self, "StretchRect", pSourceSurface=pSourceSurface, pDestSurface=pDestSurface)
        if self._lost:
            return D3D_OK
        return stretch_rect(pSourceSurface, pSourceRect, pDestSurface, pDestRect, Filter,
                            in_scene=self._in_scene,
                            can_stretch_from_textures=bool(self._caps.DevCaps2 & 0x10))

    def ColorFill(self, pSurface, pRect, color):
        """Fill a rectangle of a DEFAULT-pool surface with one colour.

        HRESULT ColorFill(IDirect3DSurface9* pSurface, CONST RECT* pRect, D3DCOLOR color);

        Python: pRect None is the whole surface; color is a D3DCOLOR DWORD (0xAARRGGBB). Returns
        D3D_OK.
        """
        from .blit import color_fill
        _same_device(self, "ColorFill", pSurface=pSurface)
        if self._lost:
            return D3D_OK
        return color_fill(pSurface, pRect, color)

    # -- not provided by these devices -----------------------------------------------------------
    def ProcessVertices(self, SrcStartIndex, DestIndex, VertexCount, pDestBuffer,
                        pVertexDecl, Flags):
        """Run software vertex processing into a vertex buffer.

        HRESULT ProcessVertices(UINT SrcStartIndex, UINT DestIndex, UINT VertexCount,
            IDirect3DVertexBuffer9* pDestBuffer, IDirect3DVertexDeclaration9* pVertexDecl,
            DWORD Flags);

        Python: not available: the call raises NotImplementedD3DError (E_NOTIMPL).
        """
        raise NotImplementedD3DError("ProcessVertices: not implemented yet (software vertex "
                                     "processing into a buffer arrives with the fixed-function "
                                     "vertex pipeline)")

    def DrawRectPatch(self, Handle, pNumSegs, pRectPatchInfo):
        """Draw a rectangular high-order patch.

        HRESULT DrawRectPatch(UINT Handle, CONST float* pNumSegs,
            CONST D3DRECTPATCH_INFO* pRectPatchInfo);

        Python: the devices report no D3DDEVCAPS_RTPATCHES, so the call raises InvalidCallError.
        """
        raise InvalidCallError("DrawRectPatch: the device reports no D3DDEVCAPS_RTPATCHES")

    def DrawTriPatch(self, Handle, pNumSegs, pTriPatchInfo):
        """Draw a triangular high-order patch.

        HRESULT DrawTriPatch(UINT Handle, CONST float* pNumSegs,
            CONST D3DTRIPATCH_INFO* pTriPatchInfo);

        Python: the devices report no D3DDEVCAPS_RTPATCHES, so the call raises InvalidCallError.
        """
        raise InvalidCallError("DrawTriPatch: the device reports no D3DDEVCAPS_RTPATCHES")

    def DeletePatch(self, Handle):
        """Free a cached high-order patch.

        HRESULT DeletePatch(UINT Handle);

        Python: the devices report no D3DDEVCAPS_RTPATCHES, so the call raises InvalidCallError.
        """
        raise InvalidCallError("DeletePatch: the device reports no D3DDEVCAPS_RTPATCHES")

"""IDirect3D9: creation, adapters, probes, caps, and CreateDevice's validation."""

from __future__ import annotations

import pytest

from device_test_helpers import present_params
from pyd3d9.constants import *  # noqa: F403
from pyd3d9.errors import D3DError, InvalidCallError, NotAvailableError
from pyd3d9.runtime.direct3d9 import Direct3DCreate9
from pyd3d9.structs import D3DPRESENT_PARAMETERS


@pytest.mark.parametrize("version", [32, 31, 32 | 0x80000000, 31 | 0x80000000])
def test_create9_accepts_sdk_versions(version):
    d3d = Direct3DCreate9(version)
    assert d3d is not None and d3d.refcount == 1


@pytest.mark.parametrize("version", [0, 30, 33, 0x80000000, -1, "32"])
def test_create9_rejects_other_versions(version):
    assert Direct3DCreate9(version) is None


def test_adapter_enumeration(d3d):
    assert d3d.GetAdapterCount() == 1
    ident = d3d.GetAdapterIdentifier(0, 0)
    assert ident.Description and ident.WHQLLevel == 0
    with pytest.raises(InvalidCallError):
        d3d.GetAdapterIdentifier(1, 0)
    assert d3d.GetAdapterModeCount(0, D3DFMT_X8R8G8B8) == 6
    assert d3d.GetAdapterModeCount(0, D3DFMT_R5G6B5) == 6
    assert d3d.GetAdapterModeCount(0, D3DFMT_A8R8G8B8) == 0
    sizes = [(m.Width, m.Height, m.RefreshRate, m.Format)
             for m in (d3d.EnumAdapterModes(0, D3DFMT_X8R8G8B8, i) for i in range(6))]
    assert sizes == [(640, 480, 60, 22), (800, 600, 60, 22), (1024, 768, 60, 22),
                     (1280, 720, 60, 22), (1280, 1024, 60, 22), (1920, 1080, 60, 22)]
    with pytest.raises(InvalidCallError):
        d3d.EnumAdapterModes(0, D3DFMT_X8R8G8B8, 6)
    mode = d3d.GetAdapterDisplayMode(0)
    assert (mode.Width, mode.Height, mode.RefreshRate, mode.Format) == (1920, 1080, 60, 22)
    assert d3d.GetAdapterMonitor(0) is None


def test_register_software_device(d3d):
    with pytest.raises(InvalidCallError):
        d3d.RegisterSoftwareDevice(None)
    with pytest.raises(D3DError) as e:
        d3d.RegisterSoftwareDevice(lambda: None)
    assert e.value.hresult == E_NOTIMPL


def test_check_device_type(d3d, devtype):
    assert d3d.CheckDeviceType(0, devtype, D3DFMT_X8R8G8B8, D3DFMT_A8R8G8B8, True) == D3D_OK
    assert d3d.CheckDeviceType(0, devtype, D3DFMT_X8R8G8B8, D3DFMT_UNKNOWN, True) == D3D_OK
    assert d3d.CheckDeviceType(0, devtype, D3DFMT_R5G6B5, D3DFMT_A8R8G8B8, True) == D3DERR_NOTAVAILABLE
    assert d3d.CheckDeviceType(0, devtype, D3DFMT_A2R10G10B10, D3DFMT_A2R10G10B10, True) == D3DERR_NOTAVAILABLE
    assert d3d.CheckDeviceType(0, devtype, D3DFMT_A2R10G10B10, D3DFMT_A2R10G10B10, False) == D3D_OK
    assert d3d.CheckDeviceType(0, D3DDEVTYPE_SW, D3DFMT_X8R8G8B8, D3DFMT_X8R8G8B8, True) == D3DERR_NOTAVAILABLE
    with pytest.raises(InvalidCallError):
        d3d.CheckDeviceType(0, 7, D3DFMT_X8R8G8B8, D3DFMT_X8R8G8B8, True)


def test_multisample_probe_returns_hr_and_quality(d3d, devtype):
    assert d3d.CheckDeviceMultiSampleType(0, devtype, D3DFMT_A8R8G8B8, True,
                                          D3DMULTISAMPLE_NONE) == (D3D_OK, 1)
    assert d3d.CheckDeviceMultiSampleType(0, devtype, D3DFMT_A8R8G8B8, True,
                                          D3DMULTISAMPLE_4_SAMPLES) == (D3DERR_NOTAVAILABLE, 0)
    with pytest.raises(InvalidCallError):
        d3d.CheckDeviceMultiSampleType(0, devtype, D3DFMT_A8R8G8B8, True, 17)


def test_caps_profiles(d3d):
    ref = d3d.GetDeviceCaps(0, D3DDEVTYPE_REF)
    hal = d3d.GetDeviceCaps(0, D3DDEVTYPE_HAL)
    assert (ref.DeviceType, hal.DeviceType) == (2, 1)
    assert (ref.DevCaps, hal.DevCaps) == (0x1BFF0, 0x19BFF0)
    assert (ref.MaxPrimitiveCount, hal.MaxPrimitiveCount) == (0x555555, 0x555555)
    assert (ref.MaxPointSize, hal.MaxPointSize) == (256.0, 256.0)
    for caps in (ref, hal):
        assert caps.MaxStreams == 16 and caps.MaxStreamStride == 508
        assert caps.NumSimultaneousRTs == 4 and caps.MaxUserClipPlanes == 8
        assert caps.VertexShaderVersion == 0xFFFE0300 and caps.PixelShaderVersion == 0xFFFF0300
        assert caps.MaxTextureWidth == 8192 and caps.MaxActiveLights == 8
    with pytest.raises(NotAvailableError):
        d3d.GetDeviceCaps(0, D3DDEVTYPE_SW)


def test_create_device_writes_back_used_values(d3d, devtype):
    pp = D3DPRESENT_PARAMETERS(Windowed=1, SwapEffect=D3DSWAPEFFECT_DISCARD)
    dev = d3d.CreateDevice(0, devtype, None, D3DCREATE_SOFTWARE_VERTEXPROCESSING, pp)
    assert (pp.BackBufferWidth, pp.BackBufferHeight, pp.BackBufferFormat, pp.BackBufferCount) == \
        (640, 480, D3DFMT_X8R8G8B8, 1)
    assert d3d.refcount == 2 and dev.refcount == 1
    assert dev.GetRenderState(D3DRS_ZENABLE) == 0
    cp = dev.GetCreationParameters()
    assert (cp.AdapterOrdinal, cp.DeviceType, cp.BehaviorFlags) == (0, devtype, 0x20)
    assert dev.Release() == 0
    assert d3d.refcount == 1


_HW = D3DCREATE_HARDWARE_VERTEXPROCESSING


@pytest.mark.parametrize("flags", [0, 0x20 | 0x40, 0x20 | 0x80, 0x10 | 0x20, 0x10 | 0x80, 0x40 | 0x1])
def test_create_device_behavior_flags_invalid(d3d, devtype, flags):
    with pytest.raises(D3DError) as e:
        d3d.CreateDevice(0, devtype, None, flags, present_params())
    assert e.value.hresult == D3DERR_INVALIDCALL


def test_puredevice_only_on_hal(d3d):
    dev = d3d.CreateDevice(0, D3DDEVTYPE_HAL, None, 0x50, present_params())
    dev.Release()
    with pytest.raises(InvalidCallError):
        d3d.CreateDevice(0, D3DDEVTYPE_REF, None, 0x50, present_params())


@pytest.mark.parametrize("fields", [
    dict(SwapEffect=0), dict(SwapEffect=4), dict(SwapEffect=5),
    dict(BackBufferCount=4),
    dict(SwapEffect=D3DSWAPEFFECT_COPY, BackBufferCount=2),
    dict(PresentationInterval=3), dict(PresentationInterval=D3DPRESENT_INTERVAL_TWO),
    dict(FullScreen_RefreshRateInHz=60),
    dict(BackBufferFormat=D3DFMT_A2R10G10B10), dict(BackBufferFormat=D3DFMT_A16B16G16R16F),
    dict(MultiSampleType=D3DMULTISAMPLE_2_SAMPLES), dict(MultiSampleQuality=1),
    dict(AutoDepthStencilFormat=D3DFMT_A8R8G8B8), dict(AutoDepthStencilFormat=D3DFMT_UNKNOWN),
    dict(Flags=0x8),
    dict(Windowed=0, BackBufferFormat=D3DFMT_UNKNOWN, BackBufferWidth=640, BackBufferHeight=480),
    dict(Windowed=0, BackBufferFormat=D3DFMT_X8R8G8B8, BackBufferWidth=641, BackBufferHeight=480),
    dict(Windowed=0, BackBufferFormat=D3DFMT_X8R8G8B8, BackBufferWidth=640, BackBufferHeight=480,
         FullScreen_RefreshRateInHz=75),
], ids=lambda f: ",".join(f"{k}={v}" for k, v in f.items()))
def test_create_device_present_parameter_rules(d3d, devtype, fields):
    pp = present_params(**fields)
    before = str(pp)
    with pytest.raises(D3DError) as e:
        d3d.CreateDevice(0, devtype, None, _HW, pp)
    assert e.value.hresult == D3DERR_INVALIDCALL
    assert str(pp) == before
    assert d3d.refcount == 1


def test_create_device_other_errors(d3d, devtype):
    with pytest.raises(InvalidCallError):
        d3d.CreateDevice(1, devtype, None, _HW, present_params())
    with pytest.raises(NotAvailableError):
        d3d.CreateDevice(0, D3DDEVTYPE_SW, None, _HW, present_params())
    with pytest.raises(InvalidCallError):
        d3d.CreateDevice(0, 9, None, _HW, present_params())
    with pytest.raises(InvalidCallError):
        d3d.CreateDevice(0, devtype, None, _HW, None)


def test_full_screen_mode_and_back_buffer_count(d3d, devtype):
    pp = present_params(Windowed=0, BackBufferWidth=800, BackBufferHeight=600,
                        BackBufferFormat=D3DFMT_X8R8G8B8, BackBufferCount=0,
                        FullScreen_RefreshRateInHz=60, SwapEffect=D3DSWAPEFFECT_FLIP,
                        EnableAutoDepthStencil=0)
    dev = d3d.CreateDevice(0, devtype, None, _HW, pp)
    assert pp.BackBufferCount == 1
    mode = dev.GetDisplayMode(0)
    assert (mode.Width, mode.Height) == (800, 600)
    dev.Release()


def test_format_probes(d3d, devtype):
    x8 = D3DFMT_X8R8G8B8
    assert d3d.CheckDeviceFormat(0, devtype, x8, D3DUSAGE_RENDERTARGET, D3DRTYPE_SURFACE,
                                 D3DFMT_A8R8G8B8) == D3D_OK
    assert d3d.CheckDeviceFormat(0, devtype, x8, D3DUSAGE_DEPTHSTENCIL, D3DRTYPE_SURFACE,
                                 D3DFMT_D24S8) == D3D_OK
    assert d3d.CheckDeviceFormat(0, devtype, x8, D3DUSAGE_DEPTHSTENCIL, D3DRTYPE_SURFACE,
                                 D3DFMT_A8R8G8B8) == D3DERR_NOTAVAILABLE
    assert d3d.CheckDeviceFormat(0, D3DDEVTYPE_SW, x8, 0, D3DRTYPE_TEXTURE,
                                 D3DFMT_A8R8G8B8) == D3DERR_NOTAVAILABLE
    assert d3d.CheckDepthStencilMatch(0, devtype, x8, D3DFMT_A8R8G8B8, D3DFMT_D24S8) == D3D_OK
    assert d3d.CheckDeviceFormatConversion(0, devtype, D3DFMT_A8R8G8B8, x8) == D3D_OK
    with pytest.raises(InvalidCallError):
        d3d.CheckDeviceFormat(1, devtype, x8, 0, D3DRTYPE_TEXTURE, D3DFMT_A8R8G8B8)

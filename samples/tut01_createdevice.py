"""Tutorial 1: CreateDevice — create a device, clear the window to blue, present.

A line-for-line port of the DirectX SDK's first tutorial. Differences, all because there is
no window: `hWnd` is None, the back buffer is given the size of the tutorial's 300×300
window (a windowless device has no client area to measure), the message loop renders one
frame, and the presented frame is read back with GetFrontBufferData and written as a PNG.
With --window the tutorial runs as in the SDK: a window (pyd3d9.window) is hWnd, Present
shows the frame in it, and the message loop runs until the window is closed.

    python samples/tut01_createdevice.py [--out gallery] [--device HAL|REF] [--size 300x300] [--window]
"""

import os
import sys

from pyd3d9 import *
from pyd3d9.window import CreateWindow

SAMPLES = os.path.dirname(os.path.abspath(__file__))
if SAMPLES not in sys.path:
    sys.path.insert(0, SAMPLES)     # the gallery imports this file by path: find _sample_app
from _sample_app import parse_args, save_front_buffer, startup

g_pD3D = None          # Used to create the D3DDevice
g_pd3dDevice = None    # Our rendering device


def InitD3D(hWnd, DeviceType, Width, Height):
    """Initializes Direct3D."""
    global g_pD3D, g_pd3dDevice
    # Create the D3D object, which is needed to create the D3DDevice.
    g_pD3D = Direct3DCreate9(D3D_SDK_VERSION)
    if g_pD3D is None:
        return E_FAIL

    # Set up the structure used to create the D3DDevice. Most parameters are zeroed out. We
    # set Windowed to TRUE, since we want to do D3D in a window, and then set the SwapEffect
    # to "discard", which is the most efficient method of presenting the back buffer to the
    # display. And we request a back buffer format that matches the current desktop display
    # format.
    d3dpp = D3DPRESENT_PARAMETERS()
    d3dpp.Windowed = TRUE
    d3dpp.SwapEffect = D3DSWAPEFFECT_DISCARD
    d3dpp.BackBufferFormat = D3DFMT_UNKNOWN
    d3dpp.BackBufferWidth, d3dpp.BackBufferHeight = Width, Height   # headless: no client area

    # Create the Direct3D device.
    try:
        g_pd3dDevice = g_pD3D.CreateDevice(D3DADAPTER_DEFAULT, DeviceType, hWnd,
                                           D3DCREATE_SOFTWARE_VERTEXPROCESSING, d3dpp)
    except D3DError:
        return E_FAIL

    # Device state would normally be set here
    return S_OK


def Cleanup():
    """Releases all previously initialized objects."""
    global g_pD3D, g_pd3dDevice
    if g_pd3dDevice is not None:
        g_pd3dDevice.Release()
        g_pd3dDevice = None
    if g_pD3D is not None:
        g_pD3D.Release()
        g_pD3D = None


def Render():
    """Draws the scene."""
    if g_pd3dDevice is None:
        return

    # Clear the backbuffer to a blue color
    g_pd3dDevice.Clear(0, None, D3DCLEAR_TARGET, D3DCOLOR_XRGB(0, 0, 255), 1.0, 0)

    # Begin the scene
    if SUCCEEDED(g_pd3dDevice.BeginScene()):
        # Rendering of scene objects can happen here

        # End the scene
        g_pd3dDevice.EndScene()

    # Present the backbuffer contents to the display
    g_pd3dDevice.Present(None, None, None, None)


def main(argv=None):
    """wWinMain: run the tutorial headless and return the paths of the PNGs written; with
    --window, run it in a window until that is closed and return []."""
    args = parse_args(argv, __doc__)
    # Create the application's window (headless: none) and initialize Direct3D
    with startup(args, "tut01", "D3D Tutorial 01: CreateDevice", CreateWindow, InitD3D, Cleanup) as hWnd:
        # The SDK renders on WM_PAINT; the window keeps the last presented frame on screen
        # (scaled when resized), so one Render() before the GetMessage loop is the same.
        Render()
        if hWnd is None:
            path = os.path.join(args.out, "tut01_createdevice_%s.png" % args.device.lower())
            return [save_front_buffer(g_pd3dDevice, path, args.width, args.height)]
        while hWnd.pump(wait=True):
            pass
        return []


if __name__ == "__main__":
    for written in main():
        print(written)

"""Tutorial 2: Vertices — a pre-transformed, Gouraud-shaded triangle from a vertex buffer.

A line-for-line port of the DirectX SDK's second tutorial: a vertex buffer is created,
filled through Lock / memcpy / Unlock with three XYZRHW|DIFFUSE vertices, and drawn with
SetStreamSource, SetFVF and DrawPrimitive. Headless, as tutorial 1: the back buffer has the
tutorial window's 300×300 size and the presented frame is written as a PNG. With --window it
runs as in the SDK: a window (pyd3d9.window) is hWnd and the PeekMessage loop renders until
the window is closed.

    python samples/tut02_vertices.py [--out gallery] [--device HAL|REF] [--size 300x300] [--window]
"""

import os
import sys

import numpy as np

from pyd3d9 import *
from pyd3d9.window import CreateWindow

SAMPLES = os.path.dirname(os.path.abspath(__file__))
if SAMPLES not in sys.path:
    sys.path.insert(0, SAMPLES)     # the gallery imports this file by path: find _sample_app
from _sample_app import parse_args, save_front_buffer, startup

g_pD3D = None          # Used to create the D3DDevice
g_pd3dDevice = None    # Our rendering device
g_pVB = None           # Buffer to hold vertices

# A structure for our custom vertex type
CUSTOMVERTEX = np.dtype([("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("rhw", "<f4"),  # transformed position
                         ("color", "<u4")])                                           # the vertex color

# Our custom FVF, which describes our custom vertex structure
D3DFVF_CUSTOMVERTEX = D3DFVF_XYZRHW | D3DFVF_DIFFUSE


def InitD3D(hWnd, DeviceType, Width, Height):
    """Initializes Direct3D."""
    global g_pD3D, g_pd3dDevice
    # Create the D3D object.
    g_pD3D = Direct3DCreate9(D3D_SDK_VERSION)
    if g_pD3D is None:
        return E_FAIL

    # Set up the structure used to create the D3DDevice
    d3dpp = D3DPRESENT_PARAMETERS()
    d3dpp.Windowed = TRUE
    d3dpp.SwapEffect = D3DSWAPEFFECT_DISCARD
    d3dpp.BackBufferFormat = D3DFMT_UNKNOWN
    d3dpp.BackBufferWidth, d3dpp.BackBufferHeight = Width, Height   # headless: no client area

    # Create the D3DDevice
    try:
        g_pd3dDevice = g_pD3D.CreateDevice(D3DADAPTER_DEFAULT, DeviceType, hWnd,
                                           D3DCREATE_SOFTWARE_VERTEXPROCESSING, d3dpp)
    except D3DError:
        return E_FAIL

    # Device state would normally be set here
    return S_OK


def InitVB(Width, Height):
    """Creates a vertex buffer and fills it with our vertices. The vertex buffer is
    basically just a chunk of memory that holds vertices. After creating it, we must Lock()
    it to gain access to the vertices, then Unlock() it when done."""
    global g_pVB
    # Initialize three vertices for rendering a triangle (scaled with the window, which the
    # SDK tutorial fixes at 300x300)
    sx, sy = Width / 300.0, Height / 300.0
    vertices = np.array([
        (150.0 * sx, 50.0 * sy, 0.5, 1.0, 0xffff0000),   # x, y, z, rhw, color
        (250.0 * sx, 250.0 * sy, 0.5, 1.0, 0xff00ff00),
        (50.0 * sx, 250.0 * sy, 0.5, 1.0, 0xff00ffff),
    ], dtype=CUSTOMVERTEX)

    # Create the vertex buffer. Here we are allocating enough memory (from the default
    # pool) to hold all our 3 custom vertices. We also specify the FVF, so the vertex
    # buffer knows what data it contains.
    try:
        g_pVB = g_pd3dDevice.CreateVertexBuffer(3 * CUSTOMVERTEX.itemsize, 0, D3DFVF_CUSTOMVERTEX,
                                                D3DPOOL_DEFAULT, None)
    except D3DError:
        return E_FAIL

    # Now we fill the vertex buffer. To do this, we need to Lock() the VB to gain access to
    # the vertices. This mechanism is required because vertex buffers may be in device
    # memory.
    try:
        pVertices = g_pVB.Lock(0, vertices.nbytes, 0)
    except D3DError:
        return E_FAIL
    pVertices[:vertices.nbytes] = vertices.view(np.uint8)   # memcpy(pVertices, vertices, sizeof(vertices))
    g_pVB.Unlock()

    return S_OK


def Cleanup():
    """Releases all previously initialized objects."""
    global g_pD3D, g_pd3dDevice, g_pVB
    if g_pVB is not None:
        g_pVB.Release()
        g_pVB = None
    if g_pd3dDevice is not None:
        g_pd3dDevice.Release()
        g_pd3dDevice = None
    if g_pD3D is not None:
        g_pD3D.Release()
        g_pD3D = None


def Render():
    """Draws the scene."""
    # Clear the backbuffer to a blue color
    g_pd3dDevice.Clear(0, None, D3DCLEAR_TARGET, D3DCOLOR_XRGB(0, 0, 255), 1.0, 0)

    # Begin the scene
    if SUCCEEDED(g_pd3dDevice.BeginScene()):
        # Draw the triangles in the vertex buffer. This is broken into a few steps. We are
        # passing the vertices down a "stream", so first we need to specify the source of
        # that stream, which is our vertex buffer. Then we need to let D3D know what vertex
        # shader to use. Full, custom vertex shaders are an advanced topic, but in most
        # cases the vertex shader is just the FVF, so that D3D knows what type of vertices
        # we are dealing with. Finally, we call DrawPrimitive() which does the actual
        # rendering of our geometry (in this case, just one triangle).
        g_pd3dDevice.SetStreamSource(0, g_pVB, 0, CUSTOMVERTEX.itemsize)
        g_pd3dDevice.SetFVF(D3DFVF_CUSTOMVERTEX)
        g_pd3dDevice.DrawPrimitive(D3DPT_TRIANGLELIST, 0, 1)

        # End the scene
        g_pd3dDevice.EndScene()

    # Present the backbuffer contents to the display
    g_pd3dDevice.Present(None, None, None, None)


def main(argv=None):
    """wWinMain: run the tutorial headless and return the paths of the PNGs written; with
    --window, run it in a window until that is closed and return []."""
    args = parse_args(argv, __doc__)
    # Create the application's window (headless: none) and initialize Direct3D
    with startup(args, "tut02", "D3D Tutorial 02: Vertices", CreateWindow, InitD3D, Cleanup) as hWnd:
        # Create the vertex buffer
        if FAILED(InitVB(args.width, args.height)):
            raise SystemExit("tut02: could not create the vertex buffer")
        if hWnd is None:
            Render()
            path = os.path.join(args.out, "tut02_vertices_%s.png" % args.device.lower())
            return [save_front_buffer(g_pd3dDevice, path, args.width, args.height)]
        # Enter the message loop: handle the pending messages, else render a frame
        while hWnd.pump():
            Render()
        return []


if __name__ == "__main__":
    for written in main():
        print(written)

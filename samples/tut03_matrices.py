"""Tutorial 3: Matrices — a triangle rotating about y, seen through view and projection.

A line-for-line port of the DirectX SDK's third tutorial: untransformed XYZ|DIFFUSE
vertices, a world matrix that turns with the time (D3DXMatrixRotationY), a view from
D3DXMatrixLookAtLH and a projection from D3DXMatrixPerspectiveFovLH; culling and lighting
are off. Headless: instead of timeGetTime() the frames are taken at `--frames` evenly spaced
times of the one-second turn (the middles of `--frames` equal slices, so that none is
edge-on), each presented and written as a PNG. With --window it runs as in the SDK: a window
(pyd3d9.window) is hWnd and the PeekMessage loop renders, turning with timeGetTime(), until
the window is closed.

    python samples/tut03_matrices.py [--out gallery] [--device HAL|REF] [--size 300x300] [--frames 4] [--window]
"""

import os
import sys
import time

import numpy as np

from d3dx import *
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
CUSTOMVERTEX = np.dtype([("x", "<f4"), ("y", "<f4"), ("z", "<f4"),   # The untransformed, 3D position for the vertex
                         ("color", "<u4")])                          # The vertex color

# Our custom FVF, which describes our custom vertex structure
D3DFVF_CUSTOMVERTEX = D3DFVF_XYZ | D3DFVF_DIFFUSE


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

    # Turn off culling, so we see the front and back of the triangle
    g_pd3dDevice.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)

    # Turn off D3D lighting, since we are providing our own vertex colors
    g_pd3dDevice.SetRenderState(D3DRS_LIGHTING, FALSE)

    return S_OK


def InitGeometry():
    """Creates the scene geometry."""
    global g_pVB
    # Initialize three vertices for rendering a triangle
    g_Vertices = np.array([
        (-1.0, -1.0, 0.0, 0xffff0000),
        (1.0, -1.0, 0.0, 0xff0000ff),
        (0.0, 1.0, 0.0, 0xffffffff),
    ], dtype=CUSTOMVERTEX)

    # Create the vertex buffer.
    try:
        g_pVB = g_pd3dDevice.CreateVertexBuffer(3 * CUSTOMVERTEX.itemsize, 0, D3DFVF_CUSTOMVERTEX,
                                                D3DPOOL_DEFAULT, None)
    except D3DError:
        return E_FAIL

    # Fill the vertex buffer.
    try:
        pVertices = g_pVB.Lock(0, g_Vertices.nbytes, 0)
    except D3DError:
        return E_FAIL
    pVertices[:g_Vertices.nbytes] = g_Vertices.view(np.uint8)   # memcpy(pVertices, g_Vertices, sizeof(g_Vertices))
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


def SetupMatrices(iTime):
    """Sets up the world, view, and projection transform matrices. `iTime` stands for the
    tutorial's timeGetTime() % 1000 (milliseconds into the one-second turn)."""
    # For our world matrix, we will just rotate the object about the y-axis.
    # Set up the rotation matrix to generate 1 full rotation (2*PI radians) every 1000 ms.
    # To avoid the loss of precision inherent in very high floating point numbers, the
    # system time is modulated by the rotation period before conversion to a radian angle.
    fAngle = iTime * (2.0 * D3DX_PI) / 1000.0
    matWorld = D3DXMatrixRotationY(fAngle)
    g_pd3dDevice.SetTransform(D3DTS_WORLD, matWorld)

    # Set up our view matrix. A view matrix can be defined given an eye point, a point to
    # lookat, and a direction for which way is up. Here, we set the eye five units back
    # along the z-axis and up three units, look at the origin, and define "up" to be in the
    # y-direction.
    vEyePt = D3DXVECTOR3(0.0, 3.0, -5.0)
    vLookatPt = D3DXVECTOR3(0.0, 0.0, 0.0)
    vUpVec = D3DXVECTOR3(0.0, 1.0, 0.0)
    matView = D3DXMatrixLookAtLH(vEyePt, vLookatPt, vUpVec)
    g_pd3dDevice.SetTransform(D3DTS_VIEW, matView)

    # For the projection matrix, we set up a perspective transform (which transforms
    # geometry from 3D view space to 2D viewport space, with a perspective divide making
    # objects smaller in the distance). To build a perpsective transform, we need the field
    # of view (1/4 pi is common), the aspect ratio, and the near and far clipping planes
    # (which define at what distances geometry should be no longer be rendered).
    matProj = D3DXMatrixPerspectiveFovLH(D3DX_PI / 4, 1.0, 1.0, 100.0)
    g_pd3dDevice.SetTransform(D3DTS_PROJECTION, matProj)


def Render(iTime):
    """Draws the scene."""
    # Clear the backbuffer to a black color
    g_pd3dDevice.Clear(0, None, D3DCLEAR_TARGET, D3DCOLOR_XRGB(0, 0, 0), 1.0, 0)

    # Begin the scene
    if SUCCEEDED(g_pd3dDevice.BeginScene()):
        # Setup the world, view, and projection matrices
        SetupMatrices(iTime)

        # Render the vertex buffer contents
        g_pd3dDevice.SetStreamSource(0, g_pVB, 0, CUSTOMVERTEX.itemsize)
        g_pd3dDevice.SetFVF(D3DFVF_CUSTOMVERTEX)
        g_pd3dDevice.DrawPrimitive(D3DPT_TRIANGLELIST, 0, 1)

        # End the scene
        g_pd3dDevice.EndScene()

    # Present the backbuffer contents to the display
    g_pd3dDevice.Present(None, None, None, None)


def timeGetTime():
    """winmm's millisecond clock, which the SDK tutorial turns the triangle by."""
    return int(time.monotonic() * 1000)


def main(argv=None):
    """wWinMain: run the tutorial headless and return the paths of the PNGs written; with
    --window, run it in a window until that is closed and return []."""
    args = parse_args(argv, __doc__, frames=4)
    # Create the application's window (headless: none) and initialize Direct3D
    with startup(args, "tut03", "D3D Tutorial 03: Matrices", CreateWindow, InitD3D, Cleanup) as hWnd:
        # Create the scene geometry
        if FAILED(InitGeometry()):
            raise SystemExit("tut03: could not create the vertex buffer")
        if hWnd is None:
            # Headless, timeGetTime() % 1000 is the middle of each of --frames equal slices
            written = []
            for frame in range(args.frames):
                iTime = (2 * frame + 1) * 1000 // (2 * args.frames)
                Render(iTime)
                path = os.path.join(args.out, "tut03_matrices_%s_t%03d.png" % (args.device.lower(), iTime))
                written.append(save_front_buffer(g_pd3dDevice, path, args.width, args.height))
            return written
        # Enter the message loop: handle the pending messages, else render a frame
        while hWnd.pump():
            Render(timeGetTime() % 1000)
        return []


if __name__ == "__main__":
    for written in main():
        print(written)

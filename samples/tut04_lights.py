"""Tutorial 4: Lights — a yellow cylinder lit by a directional light that turns with the time.

A port of the DirectX SDK's fourth tutorial: a cylinder of 50 segments drawn as one triangle
strip of untransformed XYZ|NORMAL vertices, a material whose diffuse and ambient are yellow,
one white directional light whose direction (cos(t/350), 1, sin(t/350)) turns with the time,
D3DRS_AMBIENT 0x00202020, a world matrix rotating about x by t/500 (D3DXMatrixRotationX), the
view and projection of tutorial 3, and a 16-bit z buffer. Culling is off so the inside of
the cylinder shows. Headless: instead of timeGetTime() the frames are taken at `--frames`
evenly spaced times over two seconds (the middles of equal slices), each presented and written
as a PNG. With --window it runs as in the SDK, turning with timeGetTime(), until the window is
closed.

    python samples/tut04_lights.py [--out gallery] [--device HAL|REF] [--size 300x300] [--frames 4] [--window]
"""

import math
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

# A structure for our custom vertex type. We added a normal, and omitted the color (which is
# provided by the material)
CUSTOMVERTEX = np.dtype([("position", "<f4", 3),    # The 3D position for the vertex
                         ("normal", "<f4", 3)])     # The surface normal for the vertex

# Our custom FVF, which describes our custom vertex structure
D3DFVF_CUSTOMVERTEX = D3DFVF_XYZ | D3DFVF_NORMAL

SEGMENTS = 50          # the cylinder's ring has 50 vertex pairs (the first and last coincide)
HEADLESS_SPAN_MS = 2000


def InitD3D(hWnd, DeviceType, Width, Height):
    """Initializes Direct3D."""
    global g_pD3D, g_pd3dDevice
    # Create the D3D object.
    g_pD3D = Direct3DCreate9(D3D_SDK_VERSION)
    if g_pD3D is None:
        return E_FAIL

    # Set up the structure used to create the D3DDevice. Since we are now using more complex
    # geometry, we will create a device with a zbuffer.
    d3dpp = D3DPRESENT_PARAMETERS()
    d3dpp.Windowed = TRUE
    d3dpp.SwapEffect = D3DSWAPEFFECT_DISCARD
    d3dpp.BackBufferFormat = D3DFMT_UNKNOWN
    d3dpp.BackBufferWidth, d3dpp.BackBufferHeight = Width, Height   # headless: no client area
    d3dpp.EnableAutoDepthStencil = TRUE
    d3dpp.AutoDepthStencilFormat = D3DFMT_D16

    # Create the D3DDevice
    try:
        g_pd3dDevice = g_pD3D.CreateDevice(D3DADAPTER_DEFAULT, DeviceType, hWnd,
                                           D3DCREATE_SOFTWARE_VERTEXPROCESSING, d3dpp)
    except D3DError:
        return E_FAIL

    # Turn off culling
    g_pd3dDevice.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)

    # Turn on the zbuffer
    g_pd3dDevice.SetRenderState(D3DRS_ZENABLE, TRUE)

    return S_OK


def cylinder_vertices():
    """The cylinder's strip: for each of SEGMENTS angles theta = 2*pi*i/(SEGMENTS-1), the
    bottom (sin, -1, cos) and top (sin, 1, cos) vertices, both with normal (sin, 0, cos)."""
    vertices = np.zeros(2 * SEGMENTS, dtype=CUSTOMVERTEX)
    for i in range(SEGMENTS):
        theta = np.float32((2 * D3DX_PI * i) / (SEGMENTS - 1))
        s, c = np.sin(theta, dtype=np.float32), np.cos(theta, dtype=np.float32)
        vertices[2 * i] = ((s, -1.0, c), (s, 0.0, c))
        vertices[2 * i + 1] = ((s, 1.0, c), (s, 0.0, c))
    return vertices


def InitGeometry():
    """Creates the scene geometry."""
    global g_pVB
    g_Vertices = cylinder_vertices()

    # Create the vertex buffer.
    try:
        g_pVB = g_pd3dDevice.CreateVertexBuffer(g_Vertices.nbytes, 0, D3DFVF_CUSTOMVERTEX,
                                                D3DPOOL_DEFAULT, None)
    except D3DError:
        return E_FAIL

    # Fill the vertex buffer. We are algorithmically generating a cylinder here, including
    # the normals, which are used for lighting.
    try:
        pVertices = g_pVB.Lock(0, 0, 0)
    except D3DError:
        return E_FAIL
    pVertices[:g_Vertices.nbytes] = g_Vertices.view(np.uint8)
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
    tutorial's timeGetTime() (milliseconds)."""
    # For our world matrix, we rotate the cylinder about the x-axis with the time.
    matWorld = D3DXMatrixRotationX(iTime / 500.0)
    g_pd3dDevice.SetTransform(D3DTS_WORLD, matWorld)

    # Set up our view matrix: the eye five units back along z and three up, looking at the
    # origin, "up" being y.
    vEyePt = D3DXVECTOR3(0.0, 3.0, -5.0)
    vLookatPt = D3DXVECTOR3(0.0, 0.0, 0.0)
    vUpVec = D3DXVECTOR3(0.0, 1.0, 0.0)
    matView = D3DXMatrixLookAtLH(vEyePt, vLookatPt, vUpVec)
    g_pd3dDevice.SetTransform(D3DTS_VIEW, matView)

    # The projection: a quarter-pi field of view, aspect 1, near 1 and far 100.
    matProj = D3DXMatrixPerspectiveFovLH(D3DX_PI / 4, 1.0, 1.0, 100.0)
    g_pd3dDevice.SetTransform(D3DTS_PROJECTION, matProj)


def light_direction(iTime):
    """The light's direction at `iTime` ms: (cos(t/350), 1, sin(t/350)), normalized."""
    vecDir = D3DXVECTOR3(math.cos(iTime / 350.0), 1.0, math.sin(iTime / 350.0))
    return D3DXVec3Normalize(vecDir)


def SetupLights(iTime):
    """Sets up the lights and materials for the scene."""
    # Set up a material. The material here just has the diffuse and ambient colors set to
    # yellow. Note that only one material can be used at a time.
    mtrl = D3DMATERIAL9()
    mtrl.Diffuse.r = mtrl.Ambient.r = 1.0
    mtrl.Diffuse.g = mtrl.Ambient.g = 1.0
    mtrl.Diffuse.b = mtrl.Ambient.b = 0.0
    mtrl.Diffuse.a = mtrl.Ambient.a = 1.0
    g_pd3dDevice.SetMaterial(mtrl)

    # Set up a white, directional light, with an oscillating direction. Note that many lights
    # may be active at a time (but each one slows down the rendering of our scene). However,
    # here we are just using one. Also, we need to set the D3DRS_LIGHTING renderstate to
    # enable lighting
    light = D3DLIGHT9()
    light.Type = D3DLIGHT_DIRECTIONAL
    light.Diffuse.r = 1.0
    light.Diffuse.g = 1.0
    light.Diffuse.b = 1.0
    d = light_direction(iTime)
    light.Direction = D3DVECTOR(float(d.x), float(d.y), float(d.z))
    light.Range = 1000.0
    g_pd3dDevice.SetLight(0, light)
    g_pd3dDevice.LightEnable(0, TRUE)
    g_pd3dDevice.SetRenderState(D3DRS_LIGHTING, TRUE)

    # Finally, turn on some ambient light.
    g_pd3dDevice.SetRenderState(D3DRS_AMBIENT, 0x00202020)


def Render(iTime):
    """Draws the scene."""
    # Clear the backbuffer and the zbuffer
    g_pd3dDevice.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, D3DCOLOR_XRGB(0, 0, 255), 1.0, 0)

    # Begin the scene
    if SUCCEEDED(g_pd3dDevice.BeginScene()):
        # Setup the lights and materials
        SetupLights(iTime)

        # Setup the world, view, and projection matrices
        SetupMatrices(iTime)

        # Render the vertex buffer contents
        g_pd3dDevice.SetStreamSource(0, g_pVB, 0, CUSTOMVERTEX.itemsize)
        g_pd3dDevice.SetFVF(D3DFVF_CUSTOMVERTEX)
        g_pd3dDevice.DrawPrimitive(D3DPT_TRIANGLESTRIP, 0, 2 * SEGMENTS - 2)

        # End the scene
        g_pd3dDevice.EndScene()

    # Present the backbuffer contents to the display
    g_pd3dDevice.Present(None, None, None, None)


def timeGetTime():
    """winmm's millisecond clock, which the SDK tutorial turns the cylinder and light by."""
    return int(time.monotonic() * 1000)


def headless_times(frames):
    """The stand-ins for timeGetTime() headless: the middles of `frames` equal slices of
    HEADLESS_SPAN_MS."""
    return [(2 * frame + 1) * HEADLESS_SPAN_MS // (2 * frames) for frame in range(frames)]


def main(argv=None):
    """wWinMain: run the tutorial headless and return the paths of the PNGs written; with
    --window, run it in a window until that is closed and return []."""
    args = parse_args(argv, __doc__, frames=4)
    # Create the application's window (headless: none) and initialize Direct3D
    with startup(args, "tut04", "D3D Tutorial 04: Lights", CreateWindow, InitD3D, Cleanup) as hWnd:
        # Create the geometry
        if FAILED(InitGeometry()):
            raise SystemExit("tut04: could not create the vertex buffer")
        if hWnd is None:
            written = []
            for iTime in headless_times(args.frames):
                Render(iTime)
                path = os.path.join(args.out, "tut04_lights_%s_t%04d.png" % (args.device.lower(), iTime))
                written.append(save_front_buffer(g_pd3dDevice, path, args.width, args.height))
            return written
        # Enter the message loop: handle the pending messages, else render a frame
        while hWnd.pump():
            Render(timeGetTime())
        return []


if __name__ == "__main__":
    for written in main():
        print(written)

"""Tutorial 5: Textures — the cylinder of tutorial 4, wrapped in a texture read from a file.

A port of the DirectX SDK's fifth tutorial: a cylinder of 50 segments drawn as one triangle
strip of XYZ|DIFFUSE|TEX1 vertices (white at the bottom, grey at the top), textured from an
image file with D3DXCreateTextureFromFile, the texture modulated by the vertex colour
(stage 0: COLOROP MODULATE, COLORARG1 TEXTURE, COLORARG2 DIFFUSE, ALPHAOP DISABLE), a world
matrix rotating about x by t/1000, the view and projection of tutorial 3, lighting off and a
16-bit z buffer. The SDK ships its texture (banana.bmp); this port paints its own, a 128×128
banana-skin picture, and writes it as a BMP next to the output before loading it back, so the
texture goes through the file path as in the SDK.

The SDK tutorial's SHOW_HOW_TO_USE_TCI variant (`--tci`) leaves the texture coordinates out
of the vertices and has the device generate them: TEXCOORDINDEX CAMERASPACEPOSITION, and a
texture transform (the projection, then a scale by (0.5, -0.5) and a shift by (0.5, 0.5))
with TEXTURETRANSFORMFLAGS COUNT4 | PROJECTED, so the texture is projected onto the cylinder
from the camera.

Headless, the frames are taken at `--frames` evenly spaced times over two seconds and each
written as a PNG; with --window it runs as in the SDK until the window is closed.

    python samples/tut05_textures.py [--out gallery] [--device HAL|REF] [--size 300x300] [--frames 4] [--tci] [--window]
"""

import os
import sys
import time

import numpy as np
from PIL import Image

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
g_pTexture = None      # Our texture
g_UseTCI = False       # SHOW_HOW_TO_USE_TCI: the device generates the texture coordinates

# A structure for our custom vertex type: the position, the colour and one set of texture
# coordinates (the TCI variant keeps the same vertices and ignores their coordinates).
CUSTOMVERTEX = np.dtype([("position", "<f4", 3),    # The position
                         ("color", "<u4"),          # The color
                         ("tu", "<f4"),             # The texture coordinates
                         ("tv", "<f4")])

# Our custom FVF, which describes our custom vertex structure
D3DFVF_CUSTOMVERTEX = D3DFVF_XYZ | D3DFVF_DIFFUSE | D3DFVF_TEX1

SEGMENTS = 50          # the cylinder's ring has 50 vertex pairs (the first and last coincide)
BOTTOM_COLOR = 0xFFFFFFFF
TOP_COLOR = 0xFF808080
TEXTURE_SIZE = 128
TEXTURE_FILE = "tut05_banana.bmp"
HEADLESS_SPAN_MS = 2000


def banana_picture(size=TEXTURE_SIZE):
    """The texture's picture as (size, size, 3) uint8 RGB: yellow skin shading to green at the
    top, lengthwise ridges, and brown freckles at fixed places (a seeded generator)."""
    y, x = np.mgrid[0:size, 0:size] / (size - 1.0)
    ridge = 0.85 + 0.15 * np.cos(x * 2 * np.pi * 6) ** 2
    rgb = np.stack([0.98 - 0.25 * (1 - y) ** 4, 0.86 + 0.1 * (1 - y) ** 4, 0.22 + 0.0 * y], axis=-1)
    rgb *= ridge[..., None]
    rng = np.random.default_rng(5)
    for cx, cy, r in zip(rng.uniform(0, 1, 40), rng.uniform(0.1, 1, 40), rng.uniform(0.01, 0.035, 40)):
        freckle = (x - cx) ** 2 + (y - cy) ** 2 < r * r
        rgb[freckle] = (0.45, 0.28, 0.08)
    return np.clip(np.round(rgb * 255.0), 0, 255).astype(np.uint8)


def write_texture_file(folder):
    """Paints the banana picture and writes it to `folder` as a BMP; returns its path."""
    path = os.path.join(folder, TEXTURE_FILE)
    Image.fromarray(banana_picture(), "RGB").save(path, format="BMP")
    return path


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

    # Turn off D3D lighting
    g_pd3dDevice.SetRenderState(D3DRS_LIGHTING, FALSE)

    # Turn on the zbuffer
    g_pd3dDevice.SetRenderState(D3DRS_ZENABLE, TRUE)

    return S_OK


def cylinder_vertices():
    """The cylinder's strip: for each of SEGMENTS angles theta = 2*pi*i/(SEGMENTS-1), the
    bottom (sin, -1, cos) in white with (tu, tv) = (i/(SEGMENTS-1), 1) and the top
    (sin, 1, cos) in grey with (i/(SEGMENTS-1), 0)."""
    vertices = np.zeros(2 * SEGMENTS, dtype=CUSTOMVERTEX)
    for i in range(SEGMENTS):
        theta = np.float32((2 * D3DX_PI * i) / (SEGMENTS - 1))
        s, c = np.sin(theta, dtype=np.float32), np.cos(theta, dtype=np.float32)
        tu = np.float32(i) / np.float32(SEGMENTS - 1)
        vertices[2 * i] = ((s, -1.0, c), BOTTOM_COLOR, tu, 1.0)
        vertices[2 * i + 1] = ((s, 1.0, c), TOP_COLOR, tu, 0.0)
    return vertices


def InitGeometry(texture_path):
    """Creates the scene geometry: the texture from `texture_path` and the vertex buffer."""
    global g_pVB, g_pTexture
    # Use D3DX to create a texture from a file based image
    try:
        g_pTexture = D3DXCreateTextureFromFile(g_pd3dDevice, texture_path)
    except D3DError:
        return E_FAIL

    # Create the vertex buffer.
    g_Vertices = cylinder_vertices()
    try:
        g_pVB = g_pd3dDevice.CreateVertexBuffer(g_Vertices.nbytes, 0, D3DFVF_CUSTOMVERTEX,
                                                D3DPOOL_DEFAULT, None)
    except D3DError:
        return E_FAIL

    # Fill the vertex buffer. We are setting the tu and tv texture coordinates, which range
    # from 0.0 to 1.0
    try:
        pVertices = g_pVB.Lock(0, 0, 0)
    except D3DError:
        return E_FAIL
    pVertices[:g_Vertices.nbytes] = g_Vertices.view(np.uint8)
    g_pVB.Unlock()

    return S_OK


def Cleanup():
    """Releases all previously initialized objects."""
    global g_pD3D, g_pd3dDevice, g_pVB, g_pTexture
    for name in ("g_pTexture", "g_pVB", "g_pd3dDevice", "g_pD3D"):
        obj = globals()[name]
        if obj is not None:
            obj.Release()
            globals()[name] = None


def SetupMatrices(iTime):
    """Sets up the world, view, and projection transform matrices. `iTime` stands for the
    tutorial's timeGetTime() (milliseconds)."""
    # For our world matrix, we rotate the cylinder about the x-axis with the time.
    matWorld = D3DXMatrixRotationX(iTime / 1000.0)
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


def Render(iTime):
    """Draws the scene."""
    # Clear the backbuffer and the zbuffer
    g_pd3dDevice.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, D3DCOLOR_XRGB(0, 0, 255), 1.0, 0)

    # Begin the scene
    if SUCCEEDED(g_pd3dDevice.BeginScene()):
        # Setup the world, view, and projection matrices
        SetupMatrices(iTime)

        # Setup our texture. Using textures introduces the texture stage states, which
        # govern how textures get blended together (in the case of multiple textures) and
        # lighting information. In this case, we are modulating (blending) our texture with
        # the diffuse color of the vertices.
        g_pd3dDevice.SetTexture(0, g_pTexture)
        g_pd3dDevice.SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_MODULATE)
        g_pd3dDevice.SetTextureStageState(0, D3DTSS_COLORARG1, D3DTA_TEXTURE)
        g_pd3dDevice.SetTextureStageState(0, D3DTSS_COLORARG2, D3DTA_DIFFUSE)
        g_pd3dDevice.SetTextureStageState(0, D3DTSS_ALPHAOP, D3DTOP_DISABLE)

        if g_UseTCI:
            # Note: to use D3D texture coordinate generation, use the stage state
            # D3DTSS_TEXCOORDINDEX, as shown below. In this example, we are using the
            # position of the vertex in camera space (D3DTSS_TCI_CAMERASPACEPOSITION) to
            # generate texture coordinates. Camera space is the vertex position multiplied
            # by the world and view matrices. The tex coord index (TCI) parameters are
            # passed into a texture transform, which is a 4x4 matrix which transforms the
            # x,y,z TCI coordinates into tu, tv texture coordinates.

            # In this example, the texture matrix is set up to transform the input camera
            # space coordinates (all of R^3) to projection space (-1,+1) and finally to
            # texture space (0,1).
            #    CameraSpace.xyzw = not used
            #    T(u,v) = the projection space point scaled into [0,1] and flipped in y
            mProj = g_pd3dDevice.GetTransform(D3DTS_PROJECTION)
            mTrans = D3DXMatrixTranslation(0.5, 0.5, 0.0)
            mScale = D3DXMatrixScaling(0.5, -0.5, 1.0)
            mTextureTransform = D3DXMatrixMultiply(D3DXMatrixMultiply(mProj, mScale), mTrans)
            g_pd3dDevice.SetTransform(D3DTS_TEXTURE0, mTextureTransform)
            g_pd3dDevice.SetTextureStageState(0, D3DTSS_TEXTURETRANSFORMFLAGS,
                                              D3DTTFF_COUNT4 | D3DTTFF_PROJECTED)
            g_pd3dDevice.SetTextureStageState(0, D3DTSS_TEXCOORDINDEX, D3DTSS_TCI_CAMERASPACEPOSITION)

        # Render the vertex buffer contents
        g_pd3dDevice.SetStreamSource(0, g_pVB, 0, CUSTOMVERTEX.itemsize)
        g_pd3dDevice.SetFVF(D3DFVF_CUSTOMVERTEX)
        g_pd3dDevice.DrawPrimitive(D3DPT_TRIANGLESTRIP, 0, 2 * SEGMENTS - 2)

        # End the scene
        g_pd3dDevice.EndScene()

    # Present the backbuffer contents to the display
    g_pd3dDevice.Present(None, None, None, None)


def timeGetTime():
    """winmm's millisecond clock, which the SDK tutorial turns the cylinder by."""
    return int(time.monotonic() * 1000)


def headless_times(frames):
    """The stand-ins for timeGetTime() headless: the middles of `frames` equal slices of
    HEADLESS_SPAN_MS."""
    return [(2 * frame + 1) * HEADLESS_SPAN_MS // (2 * frames) for frame in range(frames)]


def main(argv=None):
    """wWinMain: run the tutorial headless and return the paths of the PNGs written; with
    --window, run it in a window until that is closed and return []."""
    global g_UseTCI
    args = parse_args(argv, __doc__, frames=4,
                      flags={"--tci": "generate the texture coordinates (SHOW_HOW_TO_USE_TCI)"})
    g_UseTCI = args.tci
    variant = "_tci" if g_UseTCI else ""
    # Create the application's window (headless: none) and initialize Direct3D
    with startup(args, "tut05", "D3D Tutorial 05: Textures", CreateWindow, InitD3D, Cleanup) as hWnd:
        # Paint the texture file, then create the geometry and load the texture from it
        os.makedirs(args.out, exist_ok=True)
        if FAILED(InitGeometry(write_texture_file(args.out))):
            raise SystemExit("tut05: could not create the texture or the vertex buffer")
        if hWnd is None:
            written = []
            for iTime in headless_times(args.frames):
                Render(iTime)
                path = os.path.join(args.out, "tut05_textures%s_%s_t%04d.png" % (variant, args.device.lower(), iTime))
                written.append(save_front_buffer(g_pd3dDevice, path, args.width, args.height))
            return written
        # Enter the message loop: handle the pending messages, else render a frame
        while hWnd.pump():
            Render(timeGetTime())
        return []


if __name__ == "__main__":
    for written in main():
        print(written)

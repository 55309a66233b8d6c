"""`python -m pyd3d9 bench` on tiny targets: the table prints and the images are written.
(Speed is measured by the command, never asserted: DESIGN §5.)"""

import re

import pytest
from PIL import Image

import numpy as np

from pyd3d9.bench.scenes import SCENES
from pyd3d9.constants import (D3DDEVTYPE_HAL, D3DFMT_A8R8G8B8, D3DFMT_D24S8, D3DFOG_LINEAR,
                              D3DFOG_NONE, D3DFVF_DIFFUSE, D3DFVF_NORMAL, D3DFVF_XYZ,
                              D3DLIGHT_DIRECTIONAL, D3DLIGHT_POINT, D3DLIGHT_SPOT, D3DPT_TRIANGLELIST,
                              D3DRS_FOGENABLE, D3DRS_FOGEND, D3DRS_FOGSTART, D3DRS_FOGTABLEMODE,
                              D3DRS_FOGVERTEXMODE, D3DRS_LIGHTING, D3DRS_SPECULARENABLE)
from pyd3d9.testing.harness import HeadlessDevice
from pyd3d9.cli import main


#: draws2k's 2000 draws take about a minute on REF + HAL even at 32×24 (their per-draw cost
#: is what it measures); `test_draws2k_issues_its_draws` checks what it submits instead.
#: phong_ps has its own test (`test_phong_ps_row`): HAL may not run its shaders yet.
QUICK_SCENES = [name for name in SCENES if name not in ("draws2k", "phong_ps")]


def test_bench_prints_the_table_and_writes_images(tmp_path, capsys):
    assert main(["bench", "--size", "32x24", "--frames", "1", "--out", str(tmp_path),
                 "--scenes", *QUICK_SCENES]) == 0
    out = capsys.readouterr().out
    assert re.search(r"scene +draws +REF ms/frame +HAL ms/frame +REF µs/draw +HAL µs/draw +HAL/REF speed +max diff +differing +PSNR dB "
                     r"+HAL Mpix/s +HAL Mtri/s +HAL Mvtx lit/s", out)
    for name in QUICK_SCENES:
        row = re.search(rf"^{name} +{SCENES[name].draws} +([\d.]+) +([\d.]+) +(\d+) +(\d+) +(\d+)x +(\d+) +([\d.]+)% +(\S+) +(\S+) +(\S+) +(\S+)$", out, re.M)
        assert row, f"no table row for {name} in:\n{out}"
        if name == "lit3":
            assert row.group(6) == "0"                  # lighting and fog agree bit for bit
        lit_rate = row.group(11)
        if SCENES[name](32, 24).lit_vertices:
            assert float(lit_rate) > 0, f"{name} lights vertices but reports {lit_rate}"
        else:
            assert lit_rate == "-"
        for suffix in ("ref", "hal", "diff"):
            assert Image.open(tmp_path / f"{name}-{suffix}.png").size == (32, 24)


def test_bench_hal_only_and_scene_selection(tmp_path, capsys):
    assert main(["bench", "--hal-only", "--scenes", "blend8,depth50", "--size", "16x16", "--frames", "2",
                 "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert re.search(r"^blend8 +1 +- +[\d.]+ +- +\d+ +- +- +- +- +[\d.]+ +\S+ +-$", out, re.M)
    assert "depth50" in out and "sphere" not in out
    assert sorted(p.name for p in tmp_path.iterdir()) == ["blend8-hal.png", "depth50-hal.png"]


def test_bench_rejects_unknown_scene(capsys):
    assert main(["bench", "--scenes", "teapot", "--hal-only"]) == 2
    assert "unknown scene(s) teapot" in capsys.readouterr().err


def test_bench_rejects_bad_size():
    with pytest.raises(SystemExit):
        main(["bench", "--size", "640by480"])


def test_draws2k_issues_its_draws():
    """2000 DrawIndexedPrimitive calls of the 12-triangle cube, each packet carrying its own
    world matrix (captured at the backend; the backend draws nothing here)."""
    scene = SCENES["draws2k"](640, 480)
    assert scene.draws == 2000 and scene.triangles == 24000
    packets = []
    with HeadlessDevice(D3DDEVTYPE_HAL, 640, 480, D3DFMT_A8R8G8B8, D3DFMT_D24S8) as target:
        prepared = scene.prepare(target.device)
        target.device._backend.draw = lambda packet, defer=False: packets.append(packet) or 0
        target.draw(prepared.draw)
        prepared.release()
    assert len(packets) == 2000
    for packet, world in zip(packets, scene.worlds):
        assert packet.primitive_type == D3DPT_TRIANGLELIST and packet.primitive_count == 12
        assert packet.fvf == D3DFVF_XYZ | D3DFVF_DIFFUSE and packet.state.rs[D3DRS_LIGHTING] == 0
        assert np.array_equal(packet.state.world[0], world)
        assert sorted(packet.indices.tolist()) == sorted(scene.indices.tolist())
    assert len({packet.state.world[0].tobytes() for packet in packets}) == 2000


def test_lit3_submits_a_lit_fogged_sphere():
    """lit3 is one indexed draw of the 20k-triangle sphere with XYZ|NORMAL vertices, lighting
    and specular on, a directional, a point and a spot light enabled, and linear vertex fog
    (captured at the backend; the backend draws nothing here)."""
    scene = SCENES["lit3"](640, 480)
    assert scene.triangles == SCENES["sphere"](640, 480).triangles == 20000
    assert scene.lit_vertices == len(scene.vertices) > 9000
    assert np.allclose(np.linalg.norm(scene.vertices["normal"], axis=1), 1.0, atol=1e-6)
    packets = []
    with HeadlessDevice(D3DDEVTYPE_HAL, 640, 480, D3DFMT_A8R8G8B8, D3DFMT_D24S8) as target:
        prepared = scene.prepare(target.device)
        target.device._backend.draw = lambda packet, defer=False: packets.append(packet) or 0
        target.draw(prepared.draw)
        prepared.release()
    (packet,) = packets
    assert packet.primitive_count == 20000 and packet.fvf == D3DFVF_XYZ | D3DFVF_NORMAL
    rs = packet.state.rs
    assert rs[D3DRS_LIGHTING] == 1 and rs[D3DRS_SPECULARENABLE] == 1 and rs[D3DRS_FOGENABLE] == 1
    assert rs[D3DRS_FOGVERTEXMODE] == D3DFOG_LINEAR and rs[D3DRS_FOGTABLEMODE] == D3DFOG_NONE
    assert packet.state.rsf(D3DRS_FOGSTART) == np.float32(2.2) and packet.state.rsf(D3DRS_FOGEND) == np.float32(3.6)
    assert [light.Type for light in packet.state.lights] == [D3DLIGHT_DIRECTIONAL, D3DLIGHT_POINT, D3DLIGHT_SPOT]
    assert packet.state.material[4] == 24.0


def test_phong_ps_row(tmp_path, capsys):
    """phong_ps is timed on REF; on HAL too once HAL runs its shaders, else its HAL columns
    are "-" and only the REF picture is written."""
    from pyd3d9.hal.device import HalDevice
    from pyd3d9.shader import decode_program
    from d3dx import D3DXAssembleShader
    from pyd3d9.bench.scenes import PHONG_PS
    program = decode_program(np.frombuffer(D3DXAssembleShader(PHONG_PS, None, None, 0)[0].GetBufferPointer(),
                                           "<u4"),
                             "ps", "test")
    hal_runs = HalDevice().executes_shaders(program)
    assert main(["bench", "--size", "8x6", "--frames", "1", "--out", str(tmp_path),
                 "--scenes", "phong_ps"]) == 0
    out = capsys.readouterr().out
    row = re.search(r"^phong_ps +1 +([\d.]+) +(\S+) +", out, re.M)
    assert row and float(row.group(1)) > 0, out
    assert (row.group(2) != "-") == hal_runs
    written = sorted(p.name for p in tmp_path.glob("phong_ps-*.png"))
    assert written == (["phong_ps-diff.png", "phong_ps-hal.png", "phong_ps-ref.png"] if hal_runs
                       else ["phong_ps-ref.png"])


def test_phong_ps_tokens_are_the_assembled_sources():
    import numpy as np
    from d3dx import D3DXAssembleShader
    from pyd3d9.bench.scenes import PHONG_PS, PHONG_PS_TOKENS, PHONG_VS, PHONG_VS_TOKENS
    for source, tokens in ((PHONG_VS, PHONG_VS_TOKENS), (PHONG_PS, PHONG_PS_TOKENS)):
        code = D3DXAssembleShader(source, None, None, 0)[0].GetBufferPointer()
        assert tuple(int(w) for w in np.frombuffer(code, "<u4")) == tokens

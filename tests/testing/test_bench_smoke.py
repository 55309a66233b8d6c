"""`python -m pyd3d9 bench` on tiny targets: the table prints and the images are written.
(Speed is measured by the command, never asserted: DESIGN §5.)"""

import re

import pytest
from PIL import Image

from pyd3d9.bench.scenes import SCENES
from pyd3d9.cli import main


def test_bench_prints_the_table_and_writes_images(tmp_path, capsys):
    assert main(["bench", "--size", "32x24", "--frames", "1", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert re.search(r"scene +REF ms/frame +HAL ms/frame +HAL/REF speed +max diff +differing +PSNR dB "
                     r"+HAL Mpix/s +HAL Mtri/s", out)
    for name in SCENES:
        row = re.search(rf"^{name} +([\d.]+) +([\d.]+) +(\d+)x +(\d+) +([\d.]+)% +(\S+) +(\S+) +(\S+)$", out, re.M)
        assert row, f"no table row for {name} in:\n{out}"
        for suffix in ("ref", "hal", "diff"):
            assert Image.open(tmp_path / f"{name}-{suffix}.png").size == (32, 24)


def test_bench_hal_only_and_scene_selection(tmp_path, capsys):
    assert main(["bench", "--hal-only", "--scenes", "blend8,depth50", "--size", "16x16", "--frames", "2",
                 "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert re.search(r"^blend8 +- +[\d.]+ +- +- +- +- +[\d.]+ +\S+$", out, re.M)
    assert "depth50" in out and "sphere" not in out
    assert sorted(p.name for p in tmp_path.iterdir()) == ["blend8-hal.png", "depth50-hal.png"]


def test_bench_rejects_unknown_scene(capsys):
    assert main(["bench", "--scenes", "teapot", "--hal-only"]) == 2
    assert "unknown scene(s) teapot" in capsys.readouterr().err


def test_bench_rejects_bad_size():
    with pytest.raises(SystemExit):
        main(["bench", "--size", "640by480"])

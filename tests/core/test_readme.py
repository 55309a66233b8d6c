"""The README's code runs as written: the quick start and the headless PNG section."""

from __future__ import annotations

import re
import warnings
from pathlib import Path

import numpy as np
from PIL import Image

README = Path(__file__).resolve().parents[2] / "README.md"


def _python_block_after(heading: str | None) -> str:
    """The first ```python block of README.md after `heading` (None: the first in the file)."""
    text = README.read_text(encoding="utf-8")
    if heading is not None:
        assert heading in text, f"README.md has no section {heading!r}"
        text = text[text.index(heading):]
    match = re.search(r"```python\n(.*?)```", text, re.S)
    assert match, f"no python block after {heading!r}"
    return match.group(1)


def _run(code: str) -> dict:
    namespace: dict = {"__name__": "readme"}
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a leak report would mean the snippet is wrong
        exec(compile(code, str(README), "exec"), namespace)
    return namespace


def test_quick_start_runs(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    ns = _run(_python_block_after(None))
    assert ns["dev"].TestCooperativeLevel() == 0


def test_headless_png_section_writes_the_cleared_frame(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    _run(_python_block_after("## Save a frame to PNG (headless)"))
    # The snippet clears to D3DCOLOR_XRGB(255, 128, 0): every pixel is that colour, opaque.
    expected = np.array([255, 128, 0, 255], dtype=np.uint8)
    for name in ("frame.png", "backbuffer.png"):
        image = np.asarray(Image.open(tmp_path / name).convert("RGBA"))
        assert image.shape == (48, 64, 4), name
        assert (image == expected).all(), f"{name} is not the cleared colour"

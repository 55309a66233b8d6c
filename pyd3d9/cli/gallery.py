"""``python -m pyd3d9 gallery``: run every sample headless and write the gallery.

The samples live in the checkout's ``samples/`` folder (next to the ``pyd3d9`` package;
``--samples`` points elsewhere). Every ``samples/*.py`` with a ``main(argv)`` that returns the
PNG paths it wrote is a sample; they run in this process, in name order, and the gallery is
their PNGs plus an ``index.html`` listing them with each sample's title (its docstring's
first line).
"""

from __future__ import annotations

import argparse
import html
import importlib.util
import os
import sys
from pathlib import Path

HELP = "run every sample headless and write the PNG gallery with an index.html"
DEFAULT_SAMPLES = Path(__file__).resolve().parents[2] / "samples"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", default="gallery", metavar="DIR", help="output folder (default gallery/)")
    parser.add_argument("--device", choices=["HAL", "REF"], default="HAL", type=str.upper,
                        help="device type the samples render with (default HAL)")
    parser.add_argument("--size", metavar="WxH", help="back-buffer size for every sample (default: each "
                                                      "sample's own, the tutorials' 300x300)")
    parser.add_argument("--samples", default=str(DEFAULT_SAMPLES), metavar="DIR",
                        help="folder holding the samples (default: the checkout's samples/)")


def load_sample(path: Path):
    """Import one sample file as a module (named after the file, prefixed to stay private)."""
    spec = importlib.util.spec_from_file_location(f"pyd3d9_sample_{path.stem}", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def find_samples(folder: Path) -> list[Path]:
    """The sample files of `folder`: ``*.py`` that are not private (``_x.py``) or the runner."""
    return sorted(p for p in folder.glob("*.py") if not p.name.startswith("_") and p.stem != "gallery")


def run_samples(folder: Path, out: str, device: str, size: str | None) -> list[tuple[str, str, list[str]]]:
    """Run each sample; return (name, title, PNG paths) per sample."""
    entries = []
    for path in find_samples(folder):
        module = load_sample(path)
        if not callable(getattr(module, "main", None)):
            continue
        argv = ["--out", out, "--device", device] + (["--size", size] if size else [])
        written = module.main(argv)
        title = (module.__doc__ or path.stem).strip().splitlines()[0]
        entries.append((path.stem, title, list(written)))
        print(f"  {path.stem}: {len(written)} image(s)", flush=True)
    return entries


def write_index(out: str, device: str, entries) -> str:
    """index.html: one section per sample with its title and images."""
    parts = ["<!DOCTYPE html>", "<html><head><meta charset='utf-8'><title>pyd3d9 gallery</title>",
             "<style>body{font-family:sans-serif;background:#222;color:#eee}"
             "img{margin:4px;border:1px solid #555;image-rendering:pixelated}</style></head><body>",
             f"<h1>pyd3d9 sample gallery ({html.escape(device)})</h1>"]
    for name, title, images in entries:
        parts.append(f"<h2>{html.escape(name)}</h2><p>{html.escape(title)}</p><div>")
        for image in images:
            rel = os.path.relpath(image, out)
            parts.append(f"<figure style='display:inline-block'><img src='{html.escape(rel)}' "
                         f"alt='{html.escape(rel)}'><figcaption>{html.escape(rel)}</figcaption></figure>")
        parts.append("</div>")
    parts.append("</body></html>")
    path = os.path.join(out, "index.html")
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n".join(parts) + "\n")
    return path


def run(args: argparse.Namespace) -> int:
    folder = Path(args.samples)
    if not folder.is_dir():
        print(f"gallery: no samples folder at {folder} (the samples ship with the source checkout; "
              f"pass --samples DIR)", file=sys.stderr)
        return 2
    os.makedirs(args.out, exist_ok=True)
    print(f"pyd3d9 gallery: samples from {folder}, device {args.device}, into {args.out}/", flush=True)
    entries = run_samples(folder, args.out, args.device, args.size)
    print(f"wrote {sum(len(e[2]) for e in entries)} image(s) and {write_index(args.out, args.device, entries)}")
    return 0

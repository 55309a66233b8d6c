"""pyd3d9 is d3d9.dll and d3dx is d3dx9.dll: d3dx builds on pyd3d9, never the reverse."""

import re
from pathlib import Path

import pyd3d9

_IMPORT = re.compile(r"^\s*(from\s+d3dx\b|import\s+d3dx\b)", re.M)


def test_pyd3d9_never_imports_d3dx():
    root = Path(pyd3d9.__file__).parent
    offenders = [f"{p.relative_to(root.parent)}:{text[:m.start()].count(chr(10)) + 1}"
                 for p in sorted(root.rglob("*.py"))
                 for text in [p.read_text(encoding="utf-8")]
                 for m in _IMPORT.finditer(text)]
    assert offenders == []

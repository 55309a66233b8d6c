"""Run every sample in this folder headless and write the gallery (PNGs + index.html).

The same as ``python -m pyd3d9 gallery``:

    python samples/gallery.py [--out gallery] [--device HAL|REF] [--size WxH]
"""

import os
import sys

from pyd3d9.cli import main

if __name__ == "__main__":
    sys.exit(main(["gallery", "--samples", os.path.dirname(os.path.abspath(__file__))] + sys.argv[1:]))

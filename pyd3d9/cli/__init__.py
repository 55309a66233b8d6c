"""The ``python -m pyd3d9`` commands.

- ``bench``: time the benchmark scenes on REF and HAL, print the table, write images
  (`pyd3d9.cli.bench`);
- ``gallery``: run every sample headless and write the gallery (`pyd3d9.cli.gallery`);
- commands other packages add through the ``pyd3d9.commands`` entry-point group, e.g.
  d3dx's ``fxc`` (HLSL with fxc's command line, `d3dx.fxc`). Such a command gets the rest of
  the command line unparsed (fxc's ``/T``-style options are not argparse's); pyd3d9 itself
  never imports them.
"""

from __future__ import annotations

import argparse
import sys
from importlib.metadata import entry_points

from . import bench, gallery

_COMMANDS = {"bench": bench, "gallery": gallery}


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m pyd3d9",
                                     description="pyd3d9 tools: Direct3D 9 rebuilt in Python")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name, module in _COMMANDS.items():
        module.add_arguments(commands.add_parser(name, help=module.HELP, description=module.HELP))
    for point in _plugins():
        commands.add_parser(point.name, help=f"{point.value} (its own options)")
    return parser


def _plugins():
    """The installed ``pyd3d9.commands`` entry points: name -> a main(argv) -> status."""
    return entry_points(group="pyd3d9.commands")


def main(argv: list[str] | None = None) -> int:
    """Parse `argv` (default: sys.argv[1:]) and run the command; return the exit status."""
    argv = sys.argv[1:] if argv is None else argv
    plugin = {p.name: p for p in _plugins()}.get(argv[0]) if argv else None
    if plugin is not None:
        return plugin.load()(argv[1:])
    args = build_parser().parse_args(argv)
    return _COMMANDS[args.command].run(args)

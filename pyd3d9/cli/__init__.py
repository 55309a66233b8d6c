"""The ``python -m pyd3d9`` commands.

- ``bench``: time the benchmark scenes on REF and HAL, print the table, write images
  (`pyd3d9.cli.bench`);
- ``gallery``: run every sample headless and write the gallery (`pyd3d9.cli.gallery`);
- ``fxc``: compile HLSL with fxc's command line (`pyd3d9.cli.fxc`; its ``/T``-style options
  are parsed by that module, not by argparse).
"""

from __future__ import annotations

import argparse

import sys

from . import bench, fxc, gallery

_COMMANDS = {"bench": bench, "gallery": gallery}


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m pyd3d9",
                                     description="pyd3d9 tools: Direct3D 9 rebuilt in Python")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name, module in _COMMANDS.items():
        module.add_arguments(commands.add_parser(name, help=module.HELP, description=module.HELP))
    commands.add_parser("fxc", help=fxc.HELP, description=fxc.HELP)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Parse `argv` (default: sys.argv[1:]) and run the command; return the exit status."""
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ["fxc"]:
        return fxc.main(argv[1:])
    args = build_parser().parse_args(argv)
    return _COMMANDS[args.command].run(args)

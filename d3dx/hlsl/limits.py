"""How deep a program may nest, and the Python recursion the front end needs for it.

fxc's parser keeps an LR stack of `PARSER_STACK` entries that it does not grow; nesting that
overflows it is fxc's `memory exhausted` (the parser counts the entries, see
`Parser.push`).  Within that bound the recursive stages of this front end (the parser's
descent, the checker's walk) need more than Python's default 1000 frames: a parenthesis is
about 15 frames of the parser, and a long `a + a + ... + a` is one checker call per term,
although fxc's parser holds it in three entries.  `deep_recursion` raises the limit while a
stage runs; what still overflows it is reported as `memory exhausted` too.
"""

from __future__ import annotations

import sys
from contextlib import contextmanager

__all__ = ["PARSER_STACK", "RECURSION_LIMIT", "deep_recursion"]

#: Entries of fxc's parser stack (bison's YYINITDEPTH, never reallocated by fxc).
PARSER_STACK = 200

#: Python frames allowed while a front-end stage runs.  From 3.11 on, a call from Python to
#: Python uses no C stack, so the limit can be high; 3.10 keeps the C stack's margin.
RECURSION_LIMIT = 30_000 if sys.version_info >= (3, 11) else 6_000


@contextmanager
def deep_recursion():
    """Run the body with at least RECURSION_LIMIT frames of recursion allowed."""
    old = sys.getrecursionlimit()
    if old < RECURSION_LIMIT:
        sys.setrecursionlimit(RECURSION_LIMIT)
    try:
        yield
    finally:
        sys.setrecursionlimit(old)

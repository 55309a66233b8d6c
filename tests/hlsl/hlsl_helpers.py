"""Helpers of the HLSL front-end tests: run stages on source text and read the messages."""

from __future__ import annotations

from d3dx.hlsl import front_end
from d3dx.hlsl.diagnostics import CompileError, Diagnostics
from d3dx.hlsl.lexer import tokenize
from d3dx.hlsl.parser import parse
from d3dx.hlsl.preprocessor import Preprocessor


def messages(src: str, entry: str | None = "main", profile: str | None = "ps_2_0",
             **kw) -> list[str]:
    """Every message of a front-end run, as D3DX prints them (source name `memory`)."""
    return front_end(src, entry=entry, profile=profile, **kw).diagnostics.text().splitlines()


def typed(src: str, entry: str | None = None, profile: str | None = None):
    """The typed program of `src`; fails the test with the messages when it has errors."""
    r = front_end(src, entry=entry, profile=profile)
    assert r.ok, r.diagnostics.text()
    return r.program


def syntax(src: str):
    """The untyped syntax tree of `src` (preprocessed and parsed)."""
    d = Diagnostics()
    pp = Preprocessor(d)
    toks = pp.run(src)
    try:
        return parse(toks, d, pp.eof)
    except CompileError:
        raise AssertionError(d.text())


def preprocess(src: str, **kw):
    """(token texts, message lines) of a preprocessor run."""
    d = Diagnostics()
    toks = Preprocessor(d, **kw).run(src)
    return [t.text for t in toks], d.text().splitlines()


def kinds(src: str):
    return [(t.kind, t.text) for t in tokenize(src)]

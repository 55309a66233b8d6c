"""vkd3d's HLSL conformance sources through the front end (preprocess, parse, check).

The shared runner walks every .shader_test file as vkd3d's Direct3D 9 runner does, at shader
models 2.0 and 3.0: a shader block that Microsoft's compiler accepts must pass the front end
without an error; a block marked `fail` should fail (many of those fail only in later stages,
code generation and validation, which are not here yet); `[preproc]` blocks must come out of
D3DXPreprocessShader with "pass" and without "fail".  The shares measured when this test was
written are the floor: a change that loses any of them fails here.  No file is singled out.
"""

import importlib.util
import os
import sys
from collections import Counter

import pytest

from d3dx import D3DXPreprocessShader
from d3dx.hlsl import front_end

VKD3D = "/work/shared/conformance/vkd3d"

pytestmark = pytest.mark.skipif(not os.path.isfile(os.path.join(VKD3D, "runner.py")),
                                reason="the shared vkd3d corpus is not on this machine")


def _outcomes() -> Counter:
    spec = importlib.util.spec_from_file_location("vkd3d_runner", os.path.join(VKD3D, "runner.py"))
    runner = importlib.util.module_from_spec(spec)
    sys.modules["vkd3d_runner"] = runner          # its dataclasses look their module up
    spec.loader.exec_module(runner)

    class FrontEnd(runner.NullBackend):
        """The runner's back end with the front end as the compiler."""

        def compile_hlsl(self, stage, src, profile, flags, check_version=False):
            r = front_end(src, entry="main", profile=profile)
            return r.ok, b"", r.diagnostics.text()

        def compile_effect(self, src, profile, flags):
            r = front_end(src)
            return r.ok, b"", r.diagnostics.text()

        def preprocess(self, src):
            try:
                text, _ = D3DXPreprocessShader(src)
            except Exception as e:
                return False, None, str(e)
            return True, text.GetBufferPointer().decode("latin-1"), None

    counts = Counter()
    tests = os.path.join(VKD3D, "tests")
    for name in sorted(os.listdir(tests)):
        if name.endswith(".shader_test"):
            tf = runner.parse_file(os.path.join(tests, name))
            walk = runner.FileWalk(tf, FrontEnd(), (runner.SM2, runner.SM3), "compile").run()
            for b in walk.results:
                expect = b.extra.get("expect", "success").split()[0]
                counts[(b.kind, expect, b.status)] += 1
    return counts


@pytest.fixture(scope="module")
def outcomes():
    return _outcomes()


def _share(outcomes, kind, expect):
    ok = outcomes[(kind, expect, "pass")]
    return ok, ok + outcomes[(kind, expect, "fail")]


def test_shaders_that_fxc_compiles_pass_the_front_end(outcomes):
    ok, total = _share(outcomes, "compile", "success")
    assert total > 700 and ok / total >= 789 / 808, (ok, total)


def test_shaders_marked_fail_are_refused(outcomes):
    ok, total = _share(outcomes, "compile", "failure")
    assert total > 300 and ok / total >= 274 / 411, (ok, total)


def test_effects(outcomes):
    assert _share(outcomes, "effect", "success") == (14, 14)
    assert _share(outcomes, "effect", "failure") == (9, 9)


def test_preprocessor_blocks(outcomes):
    ok, total = _share(outcomes, "preproc", "success")
    assert total > 80 and ok / total >= 86 / 86, (ok, total)

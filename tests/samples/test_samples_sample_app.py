"""samples/_sample_app.py, the tutorials' shared start-up: command line and failure paths."""

import pytest

from pyd3d9 import D3DDEVTYPE_REF, E_FAIL, S_OK
from pyd3d9.cli.gallery import DEFAULT_SAMPLES, load_sample

app = load_sample(DEFAULT_SAMPLES / "_sample_app.py")


def test_parse_args_defaults_and_frames_only_on_request():
    args = app.parse_args(["--device", "ref", "--size", "40X30"], "Tutorial X: title\nmore")
    assert (args.out, args.device, args.devtype, args.width, args.height, args.window) == \
        ("gallery", "REF", D3DDEVTYPE_REF, 40, 30, False)
    assert not hasattr(args, "frames")
    assert app.parse_args([], "T", default_size=(8, 6), frames=4).frames == 4
    assert app.parse_args([], "T", default_size=(8, 6)).size == "8x6"
    with pytest.raises(SystemExit):
        app.parse_args(["--frames", "2"], "T")


@pytest.mark.parametrize("hr, message", [(E_FAIL, "tutXX: could not create the Direct3D device"),
                                         (S_OK, "tutXX: could not create the vertex buffer")])
def test_startup_failures_exit_with_the_message_and_clean_up(tmp_path, hr, message):
    calls = []
    args = app.parse_args(["--out", str(tmp_path / "out")], "T")
    with pytest.raises(SystemExit) as info:
        with app.startup(args, "tutXX", "title", None, lambda *a: calls.append(a) or hr,
                         lambda: calls.append("Cleanup")) as hWnd:
            assert hWnd is None
            raise SystemExit("tutXX: could not create the vertex buffer")
    assert str(info.value) == message
    assert calls == [(None, args.devtype, 300, 300), "Cleanup"]
    assert (tmp_path / "out").is_dir()

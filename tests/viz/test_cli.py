"""swarm-replay's exit codes and messages: 0 when written, 2 with one line on stderr (no traceback) otherwise."""

from __future__ import annotations

import shutil
import sys
import textwrap

import numpy as np
import pytest
from PIL import Image

from swarm_evolve.cli.replay import main
from swarm_evolve.viz import render
from swarm_evolve.viz.render import parse_size


def assert_user_error(result, *fragments):
    assert result.returncode == 2, result.stderr
    assert "Traceback" not in result.stderr
    for fragment in fragments:
        assert fragment in result.stderr
    assert result.stdout == ""


@pytest.mark.parametrize("name", ["run.gif", "run.html"])
def test_success_writes_the_file_and_exits_0(cli, replay_path, tmp_path, name):
    result = cli(replay_path, "--out", name, "--every", "5", "--size", "320x240", "--fps", "4")
    assert result.returncode == 0, result.stderr
    assert (tmp_path / name).is_file()
    assert f"wrote {name}" in result.stdout


def test_main_in_process_returns_0_and_honours_the_options(replay_path, tmp_path, capsys):
    out = tmp_path / "run.gif"
    assert main([str(replay_path), "--out", str(out), "--every", "4", "--size", "300x200"]) == 0
    with Image.open(out) as image:
        assert image.n_frames == 13 and image.size == (300, 200)
    assert "wrote" in capsys.readouterr().out


def test_missing_input_file(cli):
    assert_user_error(cli("absent.npz", "--out", "run.gif"), "absent.npz", "no such replay file")


def test_damaged_file(cli, tmp_path):
    (tmp_path / "noise.npz").write_bytes(np.random.default_rng(0).bytes(3000))
    assert_user_error(cli("noise.npz", "--out", "run.gif"), "noise.npz", "not a readable replay")
    assert not (tmp_path / "run.gif").exists()


def test_missing_key(cli, replay, write_replay):
    del replay["team_colour"]
    write_replay(replay)
    assert_user_error(cli("replay.npz", "--out", "run.html"), "replay.npz", "missing key", "'team_colour'")


def test_wrong_shape_key(cli, replay, write_replay):
    replay["att"] = replay["att"][:, :, :1]
    write_replay(replay)
    assert_user_error(cli("replay.npz", "--out", "run.gif"), "replay.npz", "'att'", "(50, 6, 1)", "(T, N, 3)")


def test_unknown_extension_lists_the_supported_ones(cli, replay_path):
    assert_user_error(cli(replay_path, "--out", "run.webm"), "'.webm'", ".gif", ".mp4", ".html")


@pytest.mark.parametrize("args, fragment", [
    (["--size", "big"], "WIDTHxHEIGHT"),
    (["--every", "0"], "--every"),
    (["--fps", "fast"], "--fps"),
    ([], "--out"),
])
def test_bad_arguments(cli, replay_path, args, fragment):
    out = [] if not args else ["--out", "run.gif"]
    assert_user_error(cli(replay_path, *out, *args), fragment)


def test_unwritable_output(cli, replay_path, tmp_path):
    (tmp_path / "file").write_text("not a folder")
    assert_user_error(cli(replay_path, "--out", "file/run.gif", "--size", "320x240"), "cannot write")


def test_mp4_without_ffmpeg_says_what_works_instead(cli, replay_path, tmp_path):
    empty = tmp_path / "no-tools"
    empty.mkdir()
    result = cli(replay_path, "--out", "run.mp4", path=str(empty))
    assert_user_error(result, "ffmpeg is needed for MP4", ".gif", ".html")
    assert len(result.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "run.mp4").exists()


def fake_ffmpeg(folder, body: str):
    """An executable named ffmpeg that runs `body` (Python) with `args` = its arguments."""
    folder.mkdir()
    tool = folder / "ffmpeg"
    tool.write_text(f"#!{sys.executable}\nimport sys\nargs = sys.argv[1:]\n" + textwrap.dedent(body))
    tool.chmod(0o755)
    return folder


def test_mp4_pipes_every_raw_frame_into_ffmpeg(cli, replay_path, tmp_path):
    # Stands in for ffmpeg: records its arguments and how many bytes of frames it was sent.
    tools = fake_ffmpeg(tmp_path / "tools", """
        data = sys.stdin.buffer.read()
        open(args[-1], "w").write(repr((args, len(data))))
    """)
    result = cli(replay_path, "--out", "run.mp4", "--size", "320x240", "--every", "2", "--fps", "12",
                 path=str(tools))
    assert result.returncode == 0, result.stderr
    args, n_bytes = eval((tmp_path / "run.mp4").read_text())
    assert n_bytes == 25 * 320 * 240 * 3
    assert args[args.index("-s") + 1] == "320x240" and args[args.index("-r") + 1] == "12"
    assert args[args.index("-pix_fmt") + 1] == "rgb24" and args[args.index("-i") + 1] == "-"


def test_failing_ffmpeg_is_reported_and_leaves_no_file(cli, replay_path, tmp_path):
    tools = fake_ffmpeg(tmp_path / "tools", """
        sys.stdin.buffer.read(10)
        sys.stderr.write("Unknown encoder 'libx264'\\n")
        sys.exit(1)
    """)
    result = cli(replay_path, "--out", "run.mp4", "--size", "320x240", path=str(tools))
    assert_user_error(result, "ffmpeg failed (exit code 1)", "Unknown encoder 'libx264'")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["replay.npz", "tools"]


@pytest.mark.skipif(shutil.which("ffmpeg") is None, reason="ffmpeg is optional (MP4 only) and not installed")
def test_real_ffmpeg_writes_an_mp4(replay_path, tmp_path):
    out = render(replay_path, tmp_path / "run.mp4", size=(321, 241), every=5)  # odd sizes get padded
    assert out.read_bytes()[4:8] == b"ftyp"


def test_parse_size():
    assert parse_size("640x480") == (640, 480)
    assert parse_size("640X480") == (640, 480)

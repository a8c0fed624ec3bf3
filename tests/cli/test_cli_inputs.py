"""Command-line inputs of issue #33 §5 and §6: pipes where files belong, a binary config, integers past
every limit, and a disk that fills during a run. Each ends in one line and exit code 2, no traceback and
no hang, and leaves no run folder that cannot start or resume."""

import errno
import json
import os
from pathlib import Path

import numpy as np
import pytest

from swarm_evolve.cli import evolve, run
from swarm_evolve.train import run_folder
from tests.conftest import MISSIONS

TRAIN = str(Path(__file__).parents[1] / "train" / "missions" / "train_small.yaml")
SETTINGS = ["--algo", "es", "--population", "4", "--sigma", "0.1", "--lr", "0.05", "--workers", "1", "--seed", "3",
            "--test-every", "0", "--quiet"]


def one_line(capsys, *fragments) -> str:
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("error: ") and "Traceback" not in err, err
    for fragment in fragments:
        assert fragment in err, err
    return err


@pytest.fixture
def fifo(tmp_path):
    path = tmp_path / "pipe.npz"
    os.mkfifo(path)
    return str(path)


def test_a_pipe_as_a_member_file_is_refused_without_opening_it(fifo, capsys):
    assert run.main([str(MISSIONS / "base_attack_small.yaml"), "--policy", fifo]) == 2
    one_line(capsys, f"--policy {fifo}: not a regular file")


def test_a_pipe_as_the_config_is_refused_without_opening_it(fifo, tmp_path, capsys):
    assert evolve.main([TRAIN, "--config", fifo, "--out", str(tmp_path / "r")]) == 2
    one_line(capsys, f"--config {fifo}: not a regular file")


def test_a_binary_config_is_one_line(tmp_path, capsys):
    config = tmp_path / "c.yaml"
    config.write_bytes(b"iterations: 2\n\xff\xfe\x00binary")
    assert evolve.main([TRAIN, "--config", str(config), "--out", str(tmp_path / "r")]) == 2
    one_line(capsys, f"--config {config}: byte 0xff at offset 14 is not UTF-8 text")


@pytest.mark.parametrize("flag, value, most", [("--seed", 2**64, 2**64 - 1), ("--population", 10**20, 10**7)])
def test_integers_past_their_limit_leave_no_run_folder(tmp_path, capsys, flag, value, most):
    out = tmp_path / "r"
    assert evolve.main([TRAIN, *SETTINGS, flag, str(value), "--iterations", "1", "--out", str(out)]) == 2
    one_line(capsys, f"{flag[2:]}: ", f"is out of range; expected at most {most}")
    assert not out.exists()


class FullDisk:
    """os for run_folder, whose fsync fails as on a full disk (ENOSPC, and no file name)."""

    def fsync(self, fd):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    def __getattr__(self, name):
        return getattr(os, name)


def test_a_full_disk_stops_the_run_with_one_line_and_it_resumes_bit_for_bit(tmp_path, capsys, monkeypatch):
    whole, out = tmp_path / "whole", tmp_path / "run"
    assert evolve.main([TRAIN, *SETTINGS, "--iterations", "3", "--out", str(whole)]) == 0
    assert evolve.main([TRAIN, *SETTINGS, "--iterations", "1", "--out", str(out)]) == 0
    capsys.readouterr()
    with monkeypatch.context() as patch:
        patch.setattr(run_folder, "os", FullDisk())
        assert evolve.main([TRAIN, "--resume", "--iterations", "3", "--out", str(out), "--quiet"]) == 2
    one_line(capsys, f"{out}/", "No space left on device")
    with np.load(out / "checkpoint.npz") as checkpoint:
        assert int(checkpoint["iteration"]) == 1  # the last checkpoint is kept
    assert evolve.main([TRAIN, "--resume", "--iterations", "3", "--out", str(out), "--quiet"]) == 0
    with np.load(out / "checkpoint.npz") as a, np.load(whole / "checkpoint.npz") as b:
        assert all(np.array_equal(a[k], b[k]) for k in a.files if k != "wall_time")
    rows = [json.loads(line)["train_median"] for line in (out / "metrics.jsonl").read_text().splitlines()]
    assert rows == [json.loads(line)["train_median"] for line in (whole / "metrics.jsonl").read_text().splitlines()]

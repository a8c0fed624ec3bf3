"""One writer per run folder (issue #33): a run holds an advisory lock on its folder, a second run on it is
refused in one line naming the holder's pid, a kill -9 leaves no stale lock, and a resume refuses metrics
rows that no single run wrote."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from swarm_evolve.train import TrainConfig, Trainer
from swarm_evolve.train import run_folder as rf

MISSION = str(Path(__file__).parent / "missions" / "train_small.yaml")
SETTINGS = ["--population", "4", "--sigma", "0.1", "--lr", "0.05", "--seed", "3", "--test-every", "2",
            "--test-episodes", "2", "--workers", "1", "--quiet"]


def evolve(*args):
    return [str(Path(sys.executable).with_name("swarm-evolve")), MISSION, *args]


def rows(out: Path) -> list[int]:
    return [json.loads(line)["iteration"] for line in (out / "metrics.jsonl").read_text().splitlines()]


def wait_for(condition, seconds: float = 120.0) -> None:
    deadline = time.monotonic() + seconds
    while not condition():
        assert time.monotonic() < deadline, "timed out"
        time.sleep(0.05)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="flock and kill -9")
def test_two_trainers_on_one_folder(tmp_path):
    out = tmp_path / "run"
    first = subprocess.Popen(evolve("--out", str(out), "--iterations", "100000", *SETTINGS),
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        wait_for(lambda: (out / "metrics.jsonl").exists() and len(rows(out)) >= 2)
        # A second trainer on the same folder, as a second terminal would start it: refused, naming the first.
        second = subprocess.run(evolve("--out", str(out), "--iterations", "100000", "--resume", "--quiet"),
                                capture_output=True, text=True, timeout=120)
        assert second.returncode == 2 and "Traceback" not in second.stderr, second.stderr
        assert second.stderr.strip() == (f"error: {out} is being written by another run (pid {first.pid}); wait "
                                         f"for it to end, or choose another --out"), second.stderr
        assert first.poll() is None  # the first one runs on, undisturbed
    finally:
        first.send_signal(signal.SIGKILL)
        first.wait()
    # The kill released the lock: the run resumes, and its rows are one run's, 1..N once each.
    done_before = len(rows(out))
    resumed = subprocess.run(evolve("--out", str(out), "--iterations", str(done_before + 1), "--resume", "--quiet"),
                             capture_output=True, text=True, timeout=120)
    assert resumed.returncode == 0, resumed.stderr
    assert rows(out) == list(range(1, len(rows(out)) + 1)) and len(rows(out)) >= done_before


def config(out: Path, **changes) -> TrainConfig:
    values = dict(mission=MISSION, out=str(out), iterations=2, population=4, sigma=0.1, lr=0.05, workers=1,
                  seed=3, test_every=2, test_episodes=2)
    return TrainConfig(**{**values, **changes})


def test_a_held_folder_is_refused_and_free_again_once_released(tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    with rf.FolderLock(out):
        with pytest.raises(rf.RunFolderError, match=rf"is being written by another run \(pid {os.getpid()}\)"):
            Trainer(config(out), progress=False).run()
        assert not (out / "config.json").exists()  # refused before writing anything
    assert [r["iteration"] for r in Trainer(config(out), progress=False).run()] == [1, 2]
    assert {p.name for p in out.iterdir()} >= {rf.LOCK, "config.json", "checkpoint.npz"}


def test_resume_refuses_rows_two_writers_left(tmp_path):
    """As two runs on one folder left it before the lock: rows repeated below the checkpoint. No row says
    which run's is right, so resuming is refused with the file and line named, and nothing is rewritten."""
    out = tmp_path / "run"
    Trainer(config(out), progress=False).run()
    text = (out / "metrics.jsonl").read_text()
    (out / "metrics.jsonl").write_text(text + text)  # iterations 1, 2, 1, 2 with a checkpoint at 2
    done = subprocess.run(evolve("--out", str(out), "--iterations", "4", "--resume", "--quiet"),
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 2 and "Traceback" not in done.stderr, done.stderr
    assert f"{out / 'metrics.jsonl'}: iteration 1 where 3 belongs (two runs wrote this folder?)" in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1
    assert (out / "metrics.jsonl").read_text() == text + text


def test_a_folder_holding_only_the_lock_file_is_a_run_killed_before_its_config(tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    (out / rf.LOCK).write_text("12345\n")  # a run killed -9 the moment it took the lock
    assert len(Trainer(config(out, iterations=1), resume=True, progress=False).run()) == 1

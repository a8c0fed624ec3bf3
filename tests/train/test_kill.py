"""Run folders under kill -9: at every injected point inside every write, and at random moments of a real
`swarm-evolve`, a resumed run ends bit for bit where an uninterrupted one does; the workers of a killed
run exit with it, and SIGTERM shuts a run down cleanly."""

import csv
import json
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from swarm_evolve.train import TIMING_COLUMNS, TrainConfig, Trainer

MISSION = str(Path(__file__).parent / "missions" / "train_small.yaml")
SETTINGS = dict(mission=MISSION, iterations=2, population=4, workers=1, seed=3, test_every=2, test_episodes=2,
                sigma=0.1, lr=0.05)
REPO = Path(__file__).resolve().parents[2]


def killing_trainer(out: Path, kill_at: int, **changes) -> subprocess.CompletedProcess:
    settings = [f"{k}={v}" for k, v in {**SETTINGS, **changes}.items()]
    return subprocess.run([sys.executable, "-m", "tests.train.killing_trainer", str(out), str(kill_at), *settings],
                          capture_output=True, text=True, timeout=120, cwd=REPO)


def folder_state(out: Path) -> dict:
    """What must repeat bit for bit: metrics without timings, both policies and the optimizer's state."""
    with open(out / "metrics.csv", newline="") as f:
        csv_rows = [{k: v for k, v in row.items() if k not in TIMING_COLUMNS} for row in csv.DictReader(f)]
    jsonl = [{k: v for k, v in json.loads(line).items() if k not in TIMING_COLUMNS}
             for line in (out / "metrics.jsonl").read_text().splitlines()]
    state = {"csv": csv_rows, "jsonl": jsonl}
    for name in ("best.npz", "latest.npz", "checkpoint.npz"):
        with np.load(out / name) as data:
            state.update({f"{name}/{k}": data[k].tolist() for k in data.files if k != "wall_time"})
    return state


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    out = tmp_path_factory.mktemp("kill") / "reference"
    done = killing_trainer(out, 10**9)
    assert done.returncode == 0, done.stderr
    return folder_state(out), int(done.stdout.split()[-1])


def test_a_kill_at_every_write_point_resumes_bit_for_bit(reference, tmp_path):
    expected, n_points = reference
    assert n_points > 30  # renames, closes and torn first writes of config, mission, metrics, policies, checkpoint
    for kill_at in range(1, n_points + 1):
        out = tmp_path / f"k{kill_at}"
        killed = killing_trainer(out, kill_at)
        assert killed.returncode == -signal.SIGKILL, (kill_at, killed.stderr)
        Trainer(TrainConfig(out=str(out), **SETTINGS), resume=out.exists(), progress=False).run()
        assert folder_state(out) == expected, f"kill at point {kill_at}"
        assert not [p.name for p in out.iterdir() if p.name.endswith(".tmp")]


def evolve_command(out: Path, *extra: str) -> list[str]:
    return [str(Path(sys.executable).with_name("swarm-evolve")), MISSION, "--out", str(out), "--iterations", "10",
            "--population", "6", "--workers", "2", "--seed", "3", "--test-every", "2", "--test-episodes", "2",
            "--sigma", "0.1", "--lr", "0.05", "--quiet", *extra]


def children(pid: int) -> list[int]:
    out = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            out.append(int(stat.parent.name))
    return out


def alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


def shared_files(pids: list[int]) -> set[str]:
    """The /dev/shm files (the parameter board, the queues' semaphores) these processes have mapped."""
    names = set()
    for pid in pids:
        try:
            maps = Path(f"/proc/{pid}/maps").read_text()
        except OSError:
            continue
        names |= {line.split("/dev/shm/", 1)[1].split(" (deleted)")[0] for line in maps.splitlines()
                  if "/dev/shm/" in line}
    return names


def wait_gone(pids: list[int], seconds: float) -> list[int]:
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline and any(alive(p) for p in pids):
        time.sleep(0.1)
    return [p for p in pids if alive(p)]


def start_and_signal(out: Path, delay: float, sig: int, *extra: str) -> tuple[subprocess.Popen, list[int], set[str]]:
    """Starts a run (evolve_command with `extra`) and signals it after `delay` s, or once its workers have
    the board mapped if delay is None; returns it, its child processes and their shared files."""
    # A shell that starts this suite in the background has SIGINT ignored, and the run would inherit that:
    # the child gets the default disposition, as a run started from a terminal has.
    main = subprocess.Popen(evolve_command(out, *extra), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    if delay is None:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and not any("psm_" in n for n in shared_files(children(main.pid))):
            time.sleep(0.05)
    else:
        time.sleep(delay)
    workers = children(main.pid)  # the pool's workers and the resource tracker
    shared = shared_files(workers + [main.pid])
    main.send_signal(sig)
    main.wait(timeout=60)
    return main, workers, shared


def wait_unlinked(names: set[str], seconds: float) -> set[str]:
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline and any(os.path.exists(f"/dev/shm/{n}") for n in names):
        time.sleep(0.1)
    return {n for n in names if os.path.exists(f"/dev/shm/{n}")}


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_random_kills_of_swarm_evolve_resume_bit_for_bit_and_leave_no_workers(tmp_path):
    reference = tmp_path / "reference"
    started = time.monotonic()
    subprocess.run(evolve_command(reference), check=True, timeout=300, capture_output=True)
    duration = time.monotonic() - started
    expected = folder_state(reference)
    rng = random.Random(18)
    for i in range(3):
        out = tmp_path / f"run{i}"
        delay = rng.uniform(0.1, 0.8) * duration
        main, workers, shared = start_and_signal(out, delay, signal.SIGKILL)
        assert main.returncode == -signal.SIGKILL, f"the run ended before its kill after {delay:.2f} s"
        assert wait_gone(workers, 5.0) == [], f"workers outlived their parent killed after {delay} s"
        assert wait_unlinked(shared, 5.0) == set()
        resume = ["--resume"] if out.exists() else []
        done = subprocess.run(evolve_command(out, *resume), capture_output=True, text=True, timeout=300)
        assert done.returncode == 0, done.stderr
        assert folder_state(out) == expected, f"kill after {delay} s"


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_sigterm_stops_workers_and_frees_shared_memory(tmp_path, sig):
    # Far more iterations than the test waits for, so the signal always finds the run still going.
    main, workers, shared = start_and_signal(tmp_path / "run", None, sig, "--iterations", "100000")
    stderr = main.stderr.read()
    assert workers and shared, (workers, shared)
    assert main.returncode == 130 and "interrupted" in stderr, (main.returncode, stderr)  # the child's own account
    assert wait_gone(workers, 5.0) == []
    assert not [n for n in shared if os.path.exists(f"/dev/shm/{n}")]  # freed by the run, not the tracker


# A process that creates a pool's board and is killed the moment the segment exists, before Python has
# registered it anywhere: the window that `SharedMemory(create=True)` leaves open (it starts the tracker
# only afterwards). Prints the segment's name first.
KILLED_AT_CREATION = """
import os, signal, sys
from multiprocessing import shared_memory
from swarm_evolve.evaluate import LocalPool
from swarm_evolve.layout import policy_layout
from swarm_evolve.sim import Simulator

real_open = shared_memory._posixshmem.shm_open
def open_then_die(name, flags, mode=0o777):
    fd = real_open(name, flags, mode)
    print(name.lstrip("/"), flush=True)
    os.kill(os.getpid(), signal.SIGKILL)
shared_memory._posixshmem.shm_open = open_then_die
sim = Simulator(sys.argv[1])
LocalPool({"blue": policy_layout(sim, "attack")}, workers=1)
"""


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="POSIX shared memory in /dev/shm")
def test_a_run_killed_as_its_board_is_created_leaves_no_shared_memory():
    child = subprocess.run([sys.executable, "-c", KILLED_AT_CREATION, MISSION], capture_output=True, text=True,
                           timeout=120, cwd=REPO)
    assert child.returncode == -signal.SIGKILL, child.stderr
    name = child.stdout.split()[-1]
    assert name.startswith("psm_")
    assert wait_unlinked({name}, 10.0) == set(), "the board outlived its killed owner"

"""Ctrl-C and SIGTERM end every command within about 2 s with "interrupted" and exit code 130, leaving no
child process and no shared-memory segment of theirs behind; pool workers abandon the chunk they run
rather than finishing it, and the engine's episode does not hold the command until it ends. An interrupted
swarm-evolve says the command that resumes it."""

import shlex
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tests.train.test_kill import children, shared_files, wait_gone, wait_unlinked

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc and /dev/shm")

ROOT = Path(__file__).resolve().parents[2]
BIN = Path(sys.executable).parent
POLICY = str(ROOT / "policies" / "base_attack.npz")
TRAIN_MISSION = str(ROOT / "tests" / "train" / "missions" / "train_small.yaml")
# Far longer than a test waits, so the signal always finds the command at work. On this repository's
# machines a worker's chunk of 16 base_attack episodes takes seconds: finishing it was what kept
# Ctrl-C waiting.
STOP_SECONDS = 3.0  # "about 2 s", with room for a loaded machine


def start(argv: list[str], cwd: Path) -> subprocess.Popen:
    # A shell that starts the suite in the background ignores SIGINT, and a child would inherit that: give
    # the command the default disposition, as a terminal does.
    return subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=cwd,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))


def wait_for_board(process: subprocess.Popen) -> None:
    """Until the pool's workers have its parameter board mapped: episodes are under way."""
    deadline = time.monotonic() + 90
    while time.monotonic() < deadline and not any("psm_" in n for n in shared_files(children(process.pid))):
        assert process.poll() is None, process.stderr.read()
        time.sleep(0.05)
    time.sleep(1.0)  # well inside the workers' first chunks


def interrupt(process: subprocess.Popen, sig: int) -> tuple[float, str, list[int], set[str]]:
    """Signals the command; returns the seconds it took to exit, its stderr, and its children and shared
    files as they were when it was signalled."""
    assert process.poll() is None, "the command ended before it was signalled"
    kids = children(process.pid)
    shared = shared_files(kids + [process.pid])
    sent = time.monotonic()
    process.send_signal(sig)
    try:
        _, err = process.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        process.kill()
        raise
    return time.monotonic() - sent, err, kids, shared


def check_clean_stop(process: subprocess.Popen, took: float, err: str, kids: list[int], shared: set[str]) -> None:
    assert process.returncode == 130, err
    assert err.strip().splitlines()[-1].startswith("interrupted"), err
    assert "Traceback" not in err
    assert took < STOP_SECONDS, f"took {took:.2f} s to stop"
    assert wait_gone(kids, 3.0) == [], "child processes outlived the command"
    assert wait_unlinked({n for n in shared if n.startswith("psm_")}, 1.0) == set()


SIGNALS = [signal.SIGINT, signal.SIGTERM]


@pytest.mark.parametrize("sig", SIGNALS)
def test_swarm_match_stops_at_once(sig, tmp_path):
    process = start([str(BIN / "swarm-match"), "base_attack", "--policy", f"blue={POLICY}", "--episodes", "2000",
                     "--workers", "2"], tmp_path)
    wait_for_board(process)
    check_clean_stop(process, *interrupt(process, sig))


@pytest.mark.parametrize("sig", SIGNALS)
def test_swarm_evolve_stops_at_once_and_says_how_to_resume(sig, tmp_path):
    out = tmp_path / "run"
    process = start([str(BIN / "swarm-evolve"), "base_attack", "--out", str(out), "--population", "8", "--workers", "2",
                     "--quiet"],
                    tmp_path)
    wait_for_board(process)
    took, err, kids, shared = interrupt(process, sig)
    check_clean_stop(process, took, err, kids, shared)
    hint = err.strip().splitlines()[-1]
    assert hint == f"interrupted; continue with: swarm-evolve --resume --out {out}"
    # The command as printed continues that run (here cut to one iteration, which it then has).
    command = shlex.split(hint.split("continue with: ", 1)[1])
    resumed = subprocess.run([str(BIN / command[0]), *command[1:], "--iterations", "1", "--quiet"],
                             capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert resumed.returncode == 0, resumed.stderr
    assert str(out) in resumed.stdout


def test_an_interrupt_before_the_run_wrote_its_folder_gives_no_resume_command(tmp_path, monkeypatch, capsys):
    from swarm_evolve.cli import evolve
    from swarm_evolve.train import Trainer

    def interrupted(self):
        raise KeyboardInterrupt  # as if Ctrl-C came before the run folder's config.json was written

    monkeypatch.setattr(Trainer, "run", interrupted)
    previous = signal.getsignal(signal.SIGTERM)
    code = evolve.main([TRAIN_MISSION, "--out", str(tmp_path / "run"), "--workers", "1", "--quiet"])
    assert code == 130 and capsys.readouterr().err == "interrupted\n"
    assert signal.getsignal(signal.SIGTERM) is previous  # the command's own handler is gone again


@pytest.mark.parametrize("sig", SIGNALS)
def test_swarm_run_stops_inside_a_long_episode(sig, tmp_path):
    # 50 simulated minutes of the large mission: most of a minute of engine time.
    process = start([str(BIN / "swarm-run"), "base_attack_large", "-O", "run.duration=3000"], tmp_path)
    time.sleep(4.0)
    check_clean_stop(process, *interrupt(process, sig))


@pytest.mark.parametrize("sig", SIGNALS)
def test_swarm_replay_stops_while_drawing(sig, tmp_path):
    replay = tmp_path / "ba.npz"
    subprocess.run([str(BIN / "swarm-run"), "base_attack", "--record", str(replay)], check=True,
                   capture_output=True, timeout=120)
    process = start([str(BIN / "swarm-replay"), str(replay), "--out", str(tmp_path / "ba.gif"), "--size", "1200x900"],
                    tmp_path)
    time.sleep(4.0)
    check_clean_stop(process, *interrupt(process, sig))
    assert not (tmp_path / "ba.gif").exists()

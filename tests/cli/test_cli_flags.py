"""Flags as typed: every command and benchmark script refuses an abbreviated flag (argparse would otherwise
read `--episodes 3` as `--episodes-per-sample 3`), and swarm-evolve shows its resolved settings first."""

import subprocess
import sys
from pathlib import Path

import pytest

from swarm_evolve.cli import evolve, match, replay, run

ROOT = Path(__file__).resolve().parents[2]
BENCHMARKS = ROOT / "benchmarks"
MISSION = str(ROOT / "tests" / "train" / "missions" / "train_small.yaml")
EVOLVE = str(Path(sys.executable).with_name("swarm-evolve"))


# Each flag is a prefix of exactly one real flag, which argparse's default would silently take.
@pytest.mark.parametrize("parser, argv, meant", [
    (evolve.build_parser, [MISSION, "--out", "x", "--episodes", "3"], "--episodes-per-sample"),
    (evolve.build_parser, [MISSION, "--out", "x", "--iter", "3"], "--iterations"),
    (evolve.plot_parser, ["run", "--out", "f.png", "--lab", "a"], "--label"),
    (evolve.command_parser, ["--vers"], "--version"),
    (run.build_parser, [MISSION, "--rec", "r.npz"], "--record"),
    (match.build_parser, [MISSION, "--epi", "3"], "--episodes"),
    (replay.build_parser, ["r.npz", "--out", "r.gif", "--ev", "2"], "--every"),
])
def test_every_command_refuses_an_abbreviated_flag(parser, argv, meant, capsys):
    with pytest.raises(SystemExit) as stop:
        parser().parse_args(argv)
    assert stop.value.code == 2
    typed = next(a for a in argv if a.startswith("--") and meant.startswith(a) and a != meant)
    assert f"unrecognized arguments: {typed}" in capsys.readouterr().err


def test_the_train_subcommand_refuses_abbreviations_too(tmp_path):
    done = subprocess.run([EVOLVE, "train", MISSION, "--out", str(tmp_path / "run"), "--episodes", "3"],
                          capture_output=True, text=True, timeout=60, cwd=tmp_path)
    assert done.returncode == 2 and "unrecognized arguments: --episodes 3" in done.stderr


# What a script requires before its flags are parsed (a positional, one of a required pair of options).
BENCHMARK_ARGS = {"learning": ["small"], "episode_bits": ["--compare", "bits.json"]}


# Every script, not the modules they share (bench_cli, cpu_timing), which have no command line of their own.
@pytest.mark.parametrize("script", sorted(p.stem for p in BENCHMARKS.glob("*.py")
                                          if 'if __name__ == "__main__"' in p.read_text()))
def test_every_benchmark_script_refuses_an_abbreviated_flag(script):
    # `--hel` abbreviates --help: argparse's default would print the help and exit 0.
    done = subprocess.run([sys.executable, str(BENCHMARKS / f"{script}.py"), *BENCHMARK_ARGS.get(script, []), "--hel"],
                          capture_output=True, text=True, timeout=60, cwd=ROOT)
    assert done.returncode == 2, done.stdout + done.stderr
    assert "unrecognized arguments: --hel" in done.stderr


def train(out: Path, *extra: str) -> subprocess.CompletedProcess:
    return subprocess.run([EVOLVE, MISSION, "--out", str(out), "--iterations", "1", "--population", "4",
                           "--workers", "1", "--test-every", "0", "--option", "weight_decay=0.001", *extra],
                          capture_output=True, text=True, timeout=120, cwd=ROOT)


def test_swarm_evolve_prints_every_resolved_setting_first(tmp_path):
    done = train(tmp_path / "run")
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert lines[0] == "swarm-evolve: training"
    text = "\n".join(lines[:-1])
    assert f"mission    train_small ({MISSION}), seed 0" in text
    assert "trains     attack[" in text and "parameters, fitness of team blue" in text
    # The algorithm with every option: those given and the defaults not given.
    assert "algorithm  es: N 4, sigma 0.01, lr 0.003, mirrored True, weight_decay 0.001, optimizer adam" in text
    assert "episodes   4 per iteration (N 4 x m 1), 1 iterations: 4 in all" in text
    assert "workers    1 on backend local" in text
    assert "tests      none" in text
    assert f"run folder {tmp_path / 'run'}" in text
    assert lines[-1].startswith("iteration 1, train median")  # the result still ends the output


def test_the_summary_names_the_parameters_of_each_block(tmp_path):
    done = train(tmp_path / "run")
    trains = next(line for line in done.stdout.splitlines() if line.startswith("  trains"))
    name, size = trains.split()[1].rstrip(":").rstrip("]").split("[")
    assert name == "attack" and f"{size} parameters" in trains and int(size) > 1000


def test_quiet_hides_the_summary(tmp_path):
    done = train(tmp_path / "run", "--quiet")
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines() == [done.stdout.splitlines()[-1]]
    assert done.stdout.startswith("iteration 1, train median")

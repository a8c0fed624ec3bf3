"""Training telemetry: the progress line's scores, rate and ETA; TensorBoard events for every metrics
column; the plot's labels and markers; resuming a run as the README writes it."""

import io
import json
import struct
import subprocess
import sys
from pathlib import Path

import pytest

from swarm_evolve.train import COLUMNS, TrainConfig, Trainer
from swarm_evolve.train.plot import curves_figure, plot_runs, run_label
from swarm_evolve.train.progress import Progress

MISSION = str(Path(__file__).parent / "missions" / "train_small.yaml")
SETTINGS = dict(mission=MISSION, algo="es", population=6, sigma=0.1, lr=0.05, workers=1, seed=3, test_every=2,
                test_episodes=2)


def row(median, best, mean, test=None):
    return {"blue": {"train_median": median, "train_max": best, "train_mean": mean, "test_median": test}}


class Terminal(io.StringIO):
    def isatty(self):
        return True


def test_progress_lines_show_best_mean_last_test_rate_and_eta():
    stream = io.StringIO()
    progress = Progress(total_episodes=60, stream=stream)
    progress.update(1, 3, 20, row(0.0, 50.0, 12.5))
    progress.update(2, 3, 40, row(0.0, 50.0, 25.0, test=50.0))
    progress.update(3, 3, 60, row(50.0, 50.0, 40.0))
    lines = stream.getvalue().splitlines()
    assert len(lines) == 3 and "\r" not in stream.getvalue()  # a log: one line per iteration
    assert "best 50  mean 12.5  median 0  test -" in lines[0] and "20/60" in lines[0]
    assert "test 50" in lines[2]  # the last test median stays shown between tests
    assert "ep/s" in lines[0] and "<" in lines[0]  # rate and ETA


def test_progress_redraws_in_place_on_a_terminal_and_says_nothing_when_disabled():
    terminal = Terminal()
    progress = Progress(total_episodes=40, stream=terminal)
    progress.update(1, 2, 20, row(1.0, 2.0, 1.5))
    progress.update(2, 2, 40, row(1.0, 2.0, 1.5))
    progress.close()
    assert "\r" in terminal.getvalue() and "best 2" in terminal.getvalue() and "40/40" in terminal.getvalue()
    quiet = io.StringIO()
    Progress(total_episodes=40, stream=quiet, enabled=False).update(1, 2, 20, row(1.0, 2.0, 1.5))
    assert quiet.getvalue() == ""


def test_coevolution_progress_shows_both_teams_and_their_win_rates():
    stream = io.StringIO()
    progress = Progress(total_episodes=40, stream=stream)
    blue = {"train_median": 1.0, "train_max": 2.0, "train_mean": 1.5, "test_median": None, "win_rate": 0.75}
    red = {"train_median": -1.0, "train_max": 0.5, "train_mean": -0.5, "test_median": 3.0, "win_rate": None}
    progress.update(1, 2, 20, {"blue": blue, "red": red})
    line, = stream.getvalue().splitlines()
    assert "iter 1/2  blue: best 2  mean 1.5  median 1  test -  win 75% | red: best 0.5  mean -0.5  median -1  " \
           "test 3  win -" in line, line


def read_scalars(folder: Path) -> dict:
    """tag -> [(step, value)] from the TFRecord event files, decoded with tensorboardX's protobufs."""
    from tensorboardX.proto import event_pb2

    scalars = {}
    for path in sorted(folder.glob("events.out.tfevents.*")):
        data = path.read_bytes()
        offset = 0
        while offset < len(data):
            (length,) = struct.unpack("<Q", data[offset:offset + 8])
            event = event_pb2.Event.FromString(data[offset + 12:offset + 12 + length])
            offset += 12 + length + 4  # length, its CRC, the record, its CRC
            for value in event.summary.value:
                scalars.setdefault(value.tag, []).append((event.step, value.simple_value))
    return scalars


def test_tensorboard_logs_every_metrics_column(tmp_path):
    pytest.importorskip("tensorboardX")
    out = tmp_path / "run"
    rows = Trainer(TrainConfig(out=str(out), iterations=2, **SETTINGS), progress=False, tensorboard=True).run()
    scalars = read_scalars(out / "tensorboard")
    for column in COLUMNS:
        if column == "iteration":
            continue
        logged = [r for r in rows if r[column] is not None]
        tag = column.replace("_", "/", 1) if column.startswith(("train_", "test_")) else f"run/{column}"
        assert [step for step, _ in scalars.get(tag, [])] == [r["iteration"] for r in logged], column
        assert [v for _, v in scalars.get(tag, [])] == pytest.approx([r[column] for r in logged], rel=1e-6)


def evolve(*args, cwd=None):
    exe = Path(sys.executable).with_name("swarm-evolve")
    return subprocess.run([str(exe), *args], capture_output=True, text=True, timeout=300, cwd=cwd)


def test_resume_as_the_readme_writes_it(tmp_path):
    """The README: start with every setting, then `swarm-evolve MISSION --out DIR --iterations N --resume`."""
    out = str(tmp_path / "run")
    start = evolve(MISSION, "--algo", "es", "--iterations", "2", "--population", "6", "--sigma", "0.1", "--lr", "0.05",
                   "--workers", "1", "--seed", "3", "--test-every", "2", "--test-episodes", "2", "--out", out, "--quiet")
    assert start.returncode == 0, start.stderr
    more = evolve(MISSION, "--out", out, "--iterations", "3", "--resume", "--quiet")
    assert more.returncode == 0, more.stderr
    rows = [json.loads(line) for line in (tmp_path / "run" / "metrics.jsonl").read_text().splitlines()]
    assert [r["iteration"] for r in rows] == [1, 2, 3] and rows[-1]["episodes"] == 18
    recorded = json.loads((tmp_path / "run" / "config.json").read_text())
    assert recorded["population"] == 6 and recorded["iterations"] == 3  # the count it was resumed to
    # The last line: the scores, the last test (at iteration 2, before this call) and both policy files.
    last = more.stdout.strip().splitlines()[-1]
    assert last.startswith(f"iteration 3, train median {rows[-1]['train_median']:.4g}; last test median "
                           f"{rows[1]['test_median']:.4g} at iteration 2; {out}/best.npz from iteration 2 "
                           f"(best test median {rows[1]['test_median']:.4g}), {out}/latest.npz from iteration 3"), last
    fewer = evolve(MISSION, "--out", out, "--iterations", "2", "--resume", "--quiet")
    assert fewer.returncode == 0 and fewer.stdout.strip() == \
        f"{out} already has 3 iterations (--iterations 2); nothing to do", fewer.stdout
    assert json.loads((tmp_path / "run" / "config.json").read_text())["iterations"] == 3
    changed = evolve(MISSION, "--out", out, "--iterations", "4", "--population", "8", "--resume", "--quiet")
    assert changed.returncode == 2 and "population: 6 there, 8 now" in changed.stderr
    assert len(changed.stderr.strip().splitlines()) == 1


def test_plot_labels_runs_by_algorithm_and_draws_test_markers(tmp_path):
    out = tmp_path / "run"
    rows = Trainer(TrainConfig(out=str(out), iterations=4, **SETTINGS), progress=False).run()
    assert run_label(out) == "es N=6 σ=0.1 lr=0.05 seed 3"
    train_ax, test_ax = curves_figure([out]).axes
    labels = train_ax.get_legend_handles_labels()[1]
    assert labels == ["es N=6 σ=0.1 lr=0.05 seed 3: median", "es N=6 σ=0.1 lr=0.05 seed 3: best member"]
    best = next(line for line in train_ax.get_lines() if line.get_label().endswith("best member"))
    assert list(best.get_xdata()) == [r["episodes"] for r in rows]  # the episodes axis
    assert list(best.get_ydata()) == [r["train_max"] for r in rows]
    (markers, _, _), = test_ax.containers
    assert markers.get_linestyle() == "None"  # tests are points, never joined across untested iterations
    assert list(markers.get_xdata()) == [r["episodes"] for r in rows if r["test_median"] is not None]
    assert plot_runs([out], tmp_path / "it.png", x="iteration").is_file()


def test_sep_cma_without_pycma_says_how_to_install_it(monkeypatch):
    from swarm_evolve.optim import registry
    from swarm_evolve.train.config import ConfigError, check

    monkeypatch.delitem(registry.OPTIMIZERS, "sep_cma", raising=False)
    with pytest.raises(ConfigError, match="pip install cma"):
        check(TrainConfig(out="x", algo="sep_cma", **{k: v for k, v in SETTINGS.items() if k != "algo"}))


def test_workers_default_to_the_cores_this_process_may_use():
    import os

    assert TrainConfig(mission=MISSION, out="x").workers == len(os.sched_getaffinity(0))

"""swarm-evolve end to end on a tiny mission: files, resume bit for bit, worker-count independence,
crash recovery, errors and plots."""

import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import swarm_evolve
from swarm_evolve import policy as policy_files
from swarm_evolve.train import TIMING_COLUMNS, TrainConfig, Trainer
from tests.conftest import MISSIONS
from tests.train.crashing_runner import FLAG_ENV, crash_once

MISSION = str(Path(__file__).parent / "missions" / "train_small.yaml")


def config(out, **changes) -> TrainConfig:
    values = dict(mission=MISSION, out=str(out), algo="es", iterations=4, population=6, sigma=0.1, lr=0.05,
                  workers=2, seed=3, test_every=2, test_episodes=2)
    values.update(changes)
    return TrainConfig(**values)


def untimed(rows):
    return [{k: v for k, v in row.items() if k not in TIMING_COLUMNS} for row in rows]


def evolve(*args):
    exe = Path(sys.executable).with_name("swarm-evolve")
    return subprocess.run([str(exe), *args], capture_output=True, text=True, timeout=300)


@pytest.fixture(scope="module")
def reference_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("reference") / "run"
    rows = Trainer(config(out), progress=False).run()
    return out, rows


def test_run_folder_contents(reference_run):
    out, rows = reference_run
    for name in ("config.json", "mission.yaml", "metrics.jsonl", "metrics.csv", "checkpoint.npz", "best.npz",
                 "latest.npz"):
        assert (out / name).is_file(), name
    assert [r["iteration"] for r in rows] == [1, 2, 3, 4]
    assert [r["episodes"] for r in rows] == [6, 12, 18, 24]
    assert rows[0]["test_median"] is None and rows[1]["test_median"] is not None
    csv_lines = (out / "metrics.csv").read_text().splitlines()
    assert len(csv_lines) == 5 and csv_lines[0].startswith("iteration,episodes,wall_time,train_median")
    assert json.loads((out / "config.json").read_text())["population"] == 6
    assert swarm_evolve.load_mission(out / "mission.yaml").name == "train_small"
    latest = policy_files.load(out / "latest.npz")
    assert latest.layers == (102, 16, 3) and latest.params.dtype == np.float32
    assert all(r["update_norm"] > 0 for r in rows)


def test_policy_files_run_in_swarm_run(reference_run):
    out, _ = reference_run
    exe = Path(sys.executable).with_name("swarm-run")
    done = subprocess.run([str(exe), MISSION, "--policy", f"blue={out / 'best.npz'}", "--json"],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    assert "blue" in json.loads(done.stdout)["teams"]


def test_resume_continues_bit_for_bit(reference_run, tmp_path):
    _, reference = reference_run
    out = tmp_path / "run"
    first = Trainer(config(out, iterations=2), progress=False).run()
    second = Trainer(config(out, iterations=4), resume=True, progress=False).run()
    assert [r["iteration"] for r in second] == [3, 4]
    assert untimed(first + second) == untimed(reference)
    with np.load(out / "checkpoint.npz") as a, np.load(reference_run[0] / "checkpoint.npz") as b:
        for key in a.files:
            if key != "wall_time":
                assert np.array_equal(a[key], b[key]), key
    assert untimed(json.loads(line) for line in (out / "metrics.jsonl").read_text().splitlines()) == untimed(reference)


def test_resume_drops_rows_written_after_the_last_checkpoint(reference_run, tmp_path):
    _, reference = reference_run
    out = tmp_path / "run"
    Trainer(config(out, iterations=2), progress=False).run()
    with open(out / "metrics.jsonl", "a") as f:  # as if it crashed after logging iteration 3
        f.write(json.dumps({**reference[2], "train_median": 123.0}) + "\n")
    Trainer(config(out, iterations=4), resume=True, progress=False).run()
    rows = [json.loads(line) for line in (out / "metrics.jsonl").read_text().splitlines()]
    assert untimed(rows) == untimed(reference)


def test_a_moved_run_folder_resumes_bit_for_bit_from_a_moved_mission(reference_run, tmp_path):
    """A run folder and its mission copied elsewhere (another clone, another machine) resume as written."""
    _, reference = reference_run
    first = tmp_path / "first"
    Trainer(config(first, iterations=2), progress=False).run()
    moved, mission = tmp_path / "elsewhere" / "run", tmp_path / "elsewhere" / "train_small.yaml"
    shutil.copytree(first, moved)
    shutil.copy(MISSION, mission)
    done = evolve(str(mission), "--out", str(moved), "--iterations", "4", "--resume", "--quiet")
    assert done.returncode == 0, done.stderr
    rows = [json.loads(line) for line in (moved / "metrics.jsonl").read_text().splitlines()]
    assert untimed(rows) == untimed(reference)


def test_resuming_on_an_edited_mission_is_refused_and_names_the_line(reference_run, tmp_path):
    """Same settings, same path, other content: resuming would mix two missions in one run."""
    first = tmp_path / "run"
    mission = tmp_path / "train_small.yaml"
    shutil.copy(MISSION, mission)
    Trainer(config(first, mission=str(mission), iterations=2), progress=False).run()
    text = mission.read_text()
    assert "  duration: 10\n" in text
    mission.write_text(text.replace("  duration: 10\n", "  duration: 8\n"))
    done = evolve(str(mission), "--out", str(first), "--iterations", "4", "--resume", "--quiet")
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert "was trained on another mission" in done.stderr
    assert "'duration: 10.0' there, 'duration: 8.0' now" in done.stderr, done.stderr
    assert len((first / "metrics.jsonl").read_text().splitlines()) == 2  # nothing trained on the edited one


def test_results_do_not_depend_on_the_worker_count(reference_run, tmp_path):
    _, reference = reference_run
    rows = Trainer(config(tmp_path / "one", workers=1), progress=False).run()
    assert untimed(rows) == untimed(reference)


def test_a_crashed_worker_is_replaced_and_its_work_redone(reference_run, tmp_path, monkeypatch):
    _, reference = reference_run
    flag = tmp_path / "crash-now"
    flag.write_text("")
    monkeypatch.setenv(FLAG_ENV, str(flag))
    trainer = Trainer(config(tmp_path / "run"), progress=False, runner=crash_once)
    rows = trainer.run()
    assert not flag.exists(), "the crash never happened"
    assert untimed(rows) == untimed(reference)


@pytest.mark.parametrize("algo", ["cem", "gass"])
def test_other_algorithms_train(tmp_path, algo):
    rows = Trainer(config(tmp_path / algo, algo=algo, iterations=2, test_every=0), progress=False).run()
    assert len(rows) == 2 and np.isfinite(rows[-1]["train_median"])


def test_plot_draws_both_panels(reference_run, tmp_path):
    out, _ = reference_run
    done = evolve("plot", str(out), str(out), "--label", "a", "--label", "b", "--out", str(tmp_path / "c.png"))
    assert done.returncode == 0, done.stderr
    from PIL import Image

    image = Image.open(tmp_path / "c.png")
    assert image.size[0] > image.size[1] > 200
    assert np.asarray(image.convert("L")).std() > 5


@pytest.mark.parametrize("args, fragment", [
    ((str(Path(__file__).parents[1] / "physics" / "missions" / "quadrotor.yaml"),), "has no trainable policy"),
    ((MISSION, "--population", "1"), "population"),
    ((MISSION, "--sigma", "-1"), "sigma: expected a number > 0"),
    ((MISSION, "--option", "elite_frac=2", "--algo", "cem"), "elite_frac"),
    ((MISSION, "--policy", "nope"), "has no policy 'nope'"),
    ((MISSION, "-O", "run.dt=x"), "run.dt: wrong type"),
])
def test_errors_exit_2(tmp_path, args, fragment):
    done = evolve(*args, "--iterations", "1", "--out", str(tmp_path / "run"), "--quiet")
    assert done.returncode == 2, done.stdout + done.stderr
    assert fragment in done.stderr and "Traceback" not in done.stderr


def test_training_can_start_from_a_policy_file(reference_run, tmp_path):
    out, _ = reference_run
    rows = Trainer(config(tmp_path / "run", init=str(out / "best.npz"), iterations=1, test_every=0),
                   progress=False).run()
    start = policy_files.load(out / "best.npz").params.astype(np.float64)
    assert np.linalg.norm(start) == pytest.approx(rows[0]["param_norm"], rel=0.2)


def test_a_policy_file_that_does_not_fit_is_refused(tmp_path):
    wrong = tmp_path / "wrong.npz"
    policy_files.save(wrong, np.zeros(policy_files.n_params((102, 8, 3)), np.float32), (102, 8, 3))
    done = evolve(MISSION, "--init", str(wrong), "--iterations", "1", "--out", str(tmp_path / "run"), "--quiet")
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert "102-8-3" in done.stderr and "102-16-3" in done.stderr


def test_folder_with_a_different_run_is_refused(reference_run):
    out, _ = reference_run
    done = evolve(MISSION, "--out", str(out), "--population", "8", "--iterations", "5", "--quiet")
    assert done.returncode == 2 and "already holds a different run" in done.stderr and "population" in done.stderr
    same = evolve(MISSION, "--out", str(out), "--population", "6", "--sigma", "0.1", "--lr", "0.05", "--seed", "3",
                  "--test-every", "2", "--test-episodes", "2", "--iterations", "5", "--quiet")
    assert same.returncode == 2 and "pass --resume" in same.stderr
    assert evolve(MISSION, "--out", str(out.parent / "none"), "--resume", "--quiet").returncode == 2


def test_sep_cma_trains_but_cannot_resume(tmp_path):
    pytest.importorskip("cma")
    out = tmp_path / "cma"
    rows = Trainer(config(out, algo="sep_cma", iterations=2, test_every=0), progress=False).run()
    assert len(rows) == 2 and np.isfinite(rows[-1]["train_median"])
    assert len({r["train_median"] for r in rows}) >= 1 and rows[-1]["update_norm"] > 0
    done = evolve(MISSION, "--algo", "sep_cma", "--out", str(out), "--population", "6", "--sigma", "0.1", "--lr",
                  "0.05", "--seed", "3", "--test-every", "0", "--test-episodes", "2", "--iterations", "3",
                  "--workers", "2", "--resume", "--quiet")
    assert done.returncode == 2 and "cannot be resumed" in done.stderr, done.stderr


def test_config_file_supplies_the_settings(tmp_path):
    import yaml

    path = tmp_path / "train.yaml"
    path.write_text(yaml.safe_dump({"mission": MISSION, "out": str(tmp_path / "run"), "iterations": 1,
                                    "population": 4, "sigma": 0.1, "test_every": 0}))
    done = evolve("--config", str(path), "--quiet")
    assert done.returncode == 0, done.stderr
    assert json.loads((tmp_path / "run" / "config.json").read_text())["population"] == 4
    path.write_text("iterations: [1\n")
    bad = evolve("--config", str(path), "--quiet")
    assert bad.returncode == 2 and "malformed YAML" in bad.stderr and "Traceback" not in bad.stderr
    path.write_text(yaml.safe_dump({"mission": MISSION, "out": str(tmp_path / "r2"), "populaton": 4}))
    typo = evolve("--config", str(path), "--quiet")
    assert typo.returncode == 2 and "(did you mean 'population'?)" in typo.stderr
    missing = evolve("--config", str(tmp_path / "nope.yaml"), "--quiet")
    assert missing.returncode == 2 and "cannot read the config file" in missing.stderr


def test_policies_name_the_commit_the_package_was_built_from_wherever_training_runs(tmp_path, monkeypatch):
    """The commit is stamped when the package is built, not read from the folder the trainer runs in: that
    may be the user's own project, or no git checkout at all."""
    from swarm_evolve import build_info

    repo = Path(__file__).resolve().parents[2]
    if subprocess.run(["git", "-C", str(repo), "rev-parse", "HEAD"], capture_output=True).returncode == 0:
        assert re.fullmatch(r"[0-9a-f]{40}(\+dirty)?", build_info.COMMIT), build_info.COMMIT
    monkeypatch.chdir(tmp_path)  # not a git checkout
    Trainer(config(tmp_path / "run", iterations=1, test_every=1), progress=False).run()
    assert policy_files.load(tmp_path / "run" / "latest.npz").metadata["commit"] == build_info.COMMIT

"""swarm-match: its statistics against hand-computed values, the report of a small match, and its errors."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from swarm_evolve import policy as policy_files
from swarm_evolve.match import bootstrap_interval, play_match, summarize, wilson_interval
from swarm_evolve.sim import Simulator
from tests.conftest import MISSIONS

TWO = str(Path(__file__).parent / "evaluate" / "missions" / "two_policies.yaml")


def cli(*args):
    exe = Path(sys.executable).with_name("swarm-match")
    return subprocess.run([str(exe), *args], capture_output=True, text=True, timeout=300)


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    """A random policy file per team of the two-policy mission."""
    folder = tmp_path_factory.mktemp("policies")
    sim = Simulator(TWO)
    out = {}
    for k, (team, name) in enumerate((("blue", "blue_net"), ("red", "red_net"))):
        info = sim.policies[name]
        weights = np.random.default_rng(k).normal(0, 0.5, np.asarray(sim.initial_params(name)).size)
        out[team] = folder / f"{team}.npz"
        policy_files.save(out[team], weights.astype(np.float32), info.layers, info.activation)
    return out


# -- statistics, by hand -------------------------------------------------------------------------------
def test_wilson_interval_by_hand():
    # 8 of 10: p = 0.8, z² = 3.8415; centre (0.8 + 0.19207) / 1.38415 = 0.71681,
    # half 1.95996 / 1.38415 · sqrt(0.016 + 0.0096037) = 0.22657.
    lo, hi = wilson_interval(8, 10)
    assert lo == pytest.approx(0.49016, abs=1e-4) and hi == pytest.approx(0.94333, abs=1e-4)
    # 0 of 10: centre = half = 0.19207 / 1.38415 = 0.13876, so [0, 0.27753].
    lo, hi = wilson_interval(0, 10)
    assert lo == 0.0 and hi == pytest.approx(0.27753, abs=1e-4)
    # n successes of n mirrors 0 of n.
    assert wilson_interval(10, 10)[0] == pytest.approx(1 - 0.27753, abs=1e-4)


def test_bootstrap_interval_by_hand():
    # Resampling {0, 1} twice gives means 0, 1/2, 1 with probabilities 1/4, 1/2, 1/4: the 2.5 % and 97.5 %
    # quantiles are 0 and 1.
    assert bootstrap_interval([0.0, 1.0]) == (0.0, 1.0)
    assert bootstrap_interval([3.5] * 7) == (3.5, 3.5)
    # A large sample: close to mean ± 1.96 σ / sqrt(n).
    values = np.random.default_rng(3).normal(2.0, 1.0, 400)
    lo, hi = bootstrap_interval(values)
    half = 1.96 * values.std() / np.sqrt(values.size)
    assert lo == pytest.approx(values.mean() - half, abs=0.02) and hi == pytest.approx(values.mean() + half, abs=0.02)
    assert bootstrap_interval(values, seed=1) == bootstrap_interval(values, seed=1)


def test_summary_by_hand():
    scores = {"blue": [3.0, 1.0, 2.0, 0.0], "red": [1.0, 1.0, 5.0, 0.5], "green": [2.0, 0.0, 0.0, 0.0]}
    stats = [{t: {"kills": k, "losses": 1, "base_hits": 0} for t in scores} for k in range(4)]
    report = summarize("m", "blue", {"red": "r", "green": "g"}, 0, scores, stats)
    # Margins against the best other team: 3-2, 1-1, 2-5, 0-0.5 → win, draw, loss, loss.
    assert (report.wins, report.draws, report.losses) == (1, 1, 2)
    assert report.win_rate == 0.25 and report.win_rate_ci == wilson_interval(1, 4)
    assert report.margin_mean == pytest.approx((1 + 0 - 3 - 0.5) / 4)
    assert report.teams["blue"] == {"score": 1.5, "kills": 1.5, "losses": 1.0, "base_hits": 0.0}


# -- matches -------------------------------------------------------------------------------------------
def test_match_report_and_worker_independence(files):
    one = play_match(TWO, {"blue": str(files["blue"]), "red": str(files["red"])}, episodes=8, workers=1)
    two = play_match(TWO, {"blue": str(files["blue"]), "red": str(files["red"])}, episodes=8, workers=2)
    assert one == two
    assert one.wins + one.draws + one.losses == 8 and one.team == "blue"
    assert one.opponents == {"red": str(files["red"])}
    sim = Simulator(TWO)
    from swarm_evolve.evaluate import match_seeds

    seeds = match_seeds(0, 8)
    runs = [sim.run(seed=s, policies={"blue": str(files["blue"]), "red": str(files["red"])}) for s in seeds]
    margins = [r.teams["blue"].score - r.teams["red"].score for r in runs]
    assert one.margin_mean == pytest.approx(np.mean(margins), rel=0, abs=1e-12)
    assert one.teams["red"]["kills"] == np.mean([r.teams["red"].kills for r in runs])


def test_single_team_against_the_missions_opponents(files):
    report = play_match(TWO, {"red": str(files["red"])}, episodes=4)
    assert report.team == "red" and report.opponents == {"blue": "initial weights of blue_net"}
    done = cli(str(MISSIONS / "base_attack_small.yaml"), "--policy", f"blue={files['blue']}", "--episodes", "1")
    assert done.returncode == 2 and "Traceback" not in done.stderr and "blue" in done.stderr, done.stderr


def test_cli_summary_and_json(files):
    done = cli(TWO, "--policy", f"blue={files['blue']}", "--policy", f"red={files['red']}", "--episodes", "4")
    assert done.returncode == 0, done.stderr
    assert "Wilson" in done.stdout and "bootstrap" in done.stdout
    report = json.loads(cli(TWO, "--policy", f"blue={files['blue']}", "--episodes", "3", "--json").stdout)
    assert report["episodes"] == 3 and len(report["win_rate_ci"]) == 2


@pytest.mark.parametrize("args, message", [
    (["--episodes", "0"], "--episodes"),
    (["--workers", "0"], "--workers"),
    (["--policy", "green=x.npz"], "green"),
    (["--policy", "blue=missing.npz"], "missing.npz"),
    (["--policy", "blue"], "TEAM=POLICY.npz"),
    ([], "at least one policy"),
])
def test_cli_errors(args, message):
    done = cli(TWO, *args)
    assert done.returncode == 2 and message in done.stderr and "Traceback" not in done.stderr, done.stderr
    assert len(done.stderr.strip().splitlines()) == 1


def test_a_match_on_ray_plays_the_same_games(files, ray_cluster):
    policies = {"blue": str(files["blue"]), "red": str(files["red"])}
    local = play_match(TWO, policies, episodes=6, workers=2)
    on_ray = play_match(TWO, policies, episodes=6, workers=2, backend="ray")
    assert on_ray.to_dict() == local.to_dict()

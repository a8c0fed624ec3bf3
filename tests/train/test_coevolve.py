"""Two-team co-evolution: pairing and independent noise, per-team updates, the opponent pool, resume across
both teams, worker-count independence, and the CLI around it."""

import json
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from swarm_evolve import policy as policy_files
from swarm_evolve.evaluate import (EvaluationContext, ExplicitMember, Opponent, SeededMember, episode_seeds,
                            population_distribution, population_members, run_jobs, team_noise_seed_sequence)
from swarm_evolve.layout import policy_layout
from swarm_evolve.optim import make_optimizer
from swarm_evolve.sim import Simulator
from swarm_evolve.train import TIMING_COLUMNS, TrainConfig
from swarm_evolve.train.coevolve import CoevolveConfig, Coevolver, pair_jobs
from swarm_evolve.train.opponent_pool import OpponentPool, PoolConfig

MISSION = str(Path(__file__).parents[1] / "evaluate" / "missions" / "two_policies.yaml")
TEAMS = ("blue", "red")


def config(out, pool=PoolConfig(), **changes) -> CoevolveConfig:
    values = dict(mission=MISSION, out=str(out), algo="es", iterations=4, population=6, sigma=0.1, lr=0.05,
                  workers=2, seed=5, test_every=2, test_episodes=2)
    values.update(changes)
    return CoevolveConfig(TrainConfig(**values), pool)


def untimed(rows):
    return [{k: v for k, v in row.items() if k not in TIMING_COLUMNS} for row in rows]


def cli(name, *args):
    exe = Path(sys.executable).with_name(name)
    return subprocess.run([str(exe), *args], capture_output=True, text=True, timeout=300)


POOL = PoolConfig(prob=0.5, every=1, size=2, sampling="recent")


@pytest.fixture(scope="module")
def pool_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("pool") / "run"
    return out, Coevolver(config(out, POOL), progress=False).run()


# -- pairing and noise ---------------------------------------------------------------------------------
def test_pairing_without_pool_plays_sample_i_against_sample_i():
    members = {t: [SeededMember(10 * k + i, 1.0) for i in range(3)] for k, t in enumerate(TEAMS)}
    jobs, scored_by = pair_jobs(TEAMS, members, {t: [None] * 3 for t in TEAMS}, lambda s: [100 + s])
    assert len(jobs) == 3 and scored_by == {"blue": [0, 1, 2], "red": [0, 1, 2]}
    for i, job in enumerate(jobs):
        assert job.member == members["blue"][i] and job.opponents == (Opponent("red", members["red"][i]),)
        assert job.seeds == (100 + i,)


def test_pool_draw_splits_a_pair_into_two_episodes():
    members = {t: [SeededMember(10 * k + i, 1.0) for i in range(2)] for k, t in enumerate(TEAMS)}
    past = Opponent("red", ExplicitMember(np.zeros(3)))
    jobs, scored_by = pair_jobs(TEAMS, members, {"blue": [None, past], "red": [None, None]}, lambda s: [s])
    assert len(jobs) == 3 and scored_by == {"blue": [0, 1], "red": [0, 2]}
    assert jobs[1].member == members["blue"][1] and jobs[1].opponents == (past,)
    # Red's sample 1 still plays blue's sample 1, on seeds of its own.
    assert jobs[2].side == "red" and jobs[2].opponents == (Opponent("blue", members["blue"][1]),)
    assert jobs[2].seeds == (2 + 1,)


def test_teams_draw_independent_noise():
    a = team_noise_seed_sequence(5, 0, 0).generate_state(8, np.uint64)
    b = team_noise_seed_sequence(5, 0, 1).generate_state(8, np.uint64)
    assert not set(a.tolist()) & set(b.tolist())


def test_each_team_is_updated_from_its_own_scores(tmp_path):
    """One iteration redone by hand: both populations, the paired episodes, each team's ranking of its own
    scores. Telling red blue's scores instead gives another mean, so the check can fail."""
    out = tmp_path / "run"
    Coevolver(config(out, iterations=1, workers=1, test_every=0), progress=False).run()
    sim = Simulator(MISSION)
    layouts = {t: policy_layout(sim, f"{t}_net") for t in TEAMS}
    optimizers = {t: make_optimizer("es", layouts[t].initial(), population=6, sigma=0.1, lr=0.05) for t in TEAMS}
    populations = {t: optimizers[t].ask(team_noise_seed_sequence(5, 0, k)) for k, t in enumerate(TEAMS)}
    assert not np.array_equal(populations["blue"].noise_seeds, populations["red"].noise_seeds)
    members = {t: population_members(p) for t, p in populations.items()}
    jobs, _ = pair_jobs(TEAMS, members, {t: [None] * 6 for t in TEAMS}, lambda s: episode_seeds(5, 0, s, 1))
    context = EvaluationContext(layouts)
    context.distributions = {t: population_distribution(p) for t, p in populations.items()}
    results = run_jobs(context, jobs)
    scores = {t: np.array([r.mean_score(t) for r in results]) for t in TEAMS}
    assert not np.array_equal(scores["blue"], scores["red"])
    with np.load(out / "checkpoint.npz") as state:
        for t in TEAMS:
            optimizer = make_optimizer("es", layouts[t].initial(), population=6, sigma=0.1, lr=0.05)
            optimizer.tell(populations[t], scores[t])
            assert np.array_equal(state[f"{t}/opt/mean"], optimizer.mean), t
        wrong = make_optimizer("es", layouts["red"].initial(), population=6, sigma=0.1, lr=0.05)
        wrong.tell(populations["red"], scores["blue"])
        assert not np.array_equal(state["red/opt/mean"], wrong.mean)


# -- the run folder and resume ---------------------------------------------------------------------------
def test_run_folder_has_one_subfolder_per_team(pool_run):
    out, rows = pool_run
    for name in ("config.json", "mission.yaml", "checkpoint.npz"):
        assert (out / name).is_file(), name
    for t in TEAMS:
        for name in ("metrics.jsonl", "metrics.csv", "best.npz", "latest.npz"):
            assert (out / t / name).is_file(), f"{t}/{name}"
        assert [r["iteration"] for r in rows[t]] == [1, 2, 3, 4]
        assert policy_files.load(out / t / "latest.npz").layers == (102, 8, 3)
        assert len((out / t / "metrics.csv").read_text().splitlines()) == 5
    assert json.loads((out / "config.json").read_text())["pool_prob"] == 0.5
    assert [r["episodes"] for r in rows["blue"]] == [r["episodes"] for r in rows["red"]]


def test_pool_games_after_the_first_snapshot(pool_run):
    out, rows = pool_run
    blue, red = rows["blue"], rows["red"]
    # Iteration 1 has an empty pool: one shared episode per pair. The pool holds at most 2 snapshots.
    assert blue[0]["episodes"] == 6 and blue[0]["pool_games"] == 0 and blue[0]["pool_win_rate"] is None
    assert [r["pool_size"] for r in blue] == [0, 1, 2, 2]
    games = sum(r["pool_games"] for r in blue[1:] + red[1:])
    assert 0 < games < 36  # p = 0.5 over 3 iterations x 6 samples x 2 teams
    # A pair with a pool game plays two episodes; the count matches the logged games exactly.
    assert all(r["pool_win_rate"] is not None for r in blue[1:] if r["pool_games"])
    with np.load(out / "checkpoint.npz") as state:
        assert state["pool/blue/iterations"].tolist() == [3, 4]
        assert np.array_equal(state["pool/blue/vectors"][-1], state["blue/opt/mean"])


def test_resume_continues_both_teams_bit_for_bit(pool_run, tmp_path):
    reference, reference_rows = pool_run
    out = tmp_path / "run"
    first = Coevolver(config(out, POOL, iterations=2, workers=1), progress=False).run()
    second = Coevolver(config(out, POOL, iterations=4, workers=1), resume=True, progress=False).run()
    for t in TEAMS:
        assert [r["iteration"] for r in second[t]] == [3, 4]
        assert untimed(first[t] + second[t]) == untimed(reference_rows[t])  # also: 1 worker == 2 workers
        for name in ("best.npz", "latest.npz"):
            assert np.array_equal(policy_files.load(out / t / name).params,
                                  policy_files.load(reference / t / name).params)
    with np.load(out / "checkpoint.npz") as a, np.load(reference / "checkpoint.npz") as b:
        assert sorted(a.files) == sorted(b.files)
        for key in a.files:
            if key != "wall_time":
                assert np.array_equal(a[key], b[key]), key


def test_resume_refuses_another_pool_setting(pool_run, tmp_path):
    from swarm_evolve.train import TrainError

    out = tmp_path / "run"
    Coevolver(config(out, POOL, iterations=1), progress=False).run()
    with pytest.raises(TrainError, match="pool_prob"):
        Coevolver(config(out, PoolConfig(prob=0.25, every=1, size=2, sampling="recent")), resume=True)


# -- the pool itself ------------------------------------------------------------------------------------
def test_pool_keeps_the_newest_snapshots():
    pool = OpponentPool(2, PoolConfig(prob=1.0, every=1, size=2))
    for k in range(1, 4):
        pool.add(k, np.full(2, float(k)))
    assert pool.iterations.tolist() == [2, 3] and pool.vectors[:, 0].tolist() == [2.0, 3.0]


@pytest.mark.parametrize("sampling, expected", [("uniform", [1 / 3] * 3), ("recent", [1 / 6, 2 / 6, 3 / 6])])
def test_pool_sampling_rules(sampling, expected):
    pool = OpponentPool(1, PoolConfig(prob=1.0, every=1, size=3, sampling=sampling))
    for k in range(3):
        pool.add(k, np.zeros(1))
    rng = np.random.default_rng(0)
    counts = np.bincount([pool.draw(rng) for _ in range(30_000)], minlength=3) / 30_000
    assert np.allclose(counts, expected, atol=0.01)


def test_pool_probability_and_empty_pool():
    rng = np.random.default_rng(1)
    empty = OpponentPool(1, PoolConfig(prob=1.0))
    assert empty.draw(rng) is None
    pool = OpponentPool(1, PoolConfig(prob=0.3))
    pool.add(0, np.zeros(1))
    drawn = [pool.draw(rng) for _ in range(20_000)]
    assert abs(np.mean([d is not None for d in drawn]) - 0.3) < 0.015
    # Every draw takes two numbers, played or not, so one sample's outcome never shifts the next one's.
    a, b = np.random.default_rng(2), np.random.default_rng(2)
    OpponentPool(1, PoolConfig(prob=0.0)).draw(a)
    b.random(2)
    assert a.random() == b.random()


# -- the command line -----------------------------------------------------------------------------------
def test_cli_coevolve_plot_and_match(tmp_path):
    out = tmp_path / "run"
    done = cli("swarm-evolve", MISSION, "--coevolve", "--out", str(out), "--iterations", "2", "--population", "4",
               "--sigma", "0.1", "--test-every", "1", "--test-episodes", "2", "--pool-prob", "0.5",
               "--pool-every", "1", "--quiet")
    assert done.returncode == 0, done.stderr
    assert "blue" in done.stdout and "red" in done.stdout
    png = tmp_path / "fig6.png"
    plotted = cli("swarm-evolve", "plot", str(out), "--out", str(png))
    assert plotted.returncode == 0, plotted.stderr
    assert png.stat().st_size > 10_000
    match = cli("swarm-match", MISSION, "--policy", f"blue={out / 'blue' / 'best.npz'}",
                "--policy", f"red={out / 'red' / 'best.npz'}", "--episodes", "6", "--json")
    assert match.returncode == 0, match.stderr
    report = json.loads(match.stdout)
    assert report["team"] == "blue" and report["wins"] + report["draws"] + report["losses"] == 6
    assert set(report["teams"]) == {"blue", "red"}


@pytest.mark.parametrize("args, message", [
    (["--coevolve", "--policy", "blue_net"], "drop --policy"),
    (["--pool-prob", "0.5"], "part of --coevolve"),
    (["--coevolve", "--pool-prob", "1.5"], "pool_prob"),
    (["--coevolve", "--pool-every", "0"], "pool_every"),
])
def test_cli_coevolve_errors(tmp_path, args, message):
    done = cli("swarm-evolve", MISSION, "--out", str(tmp_path / "run"), "--iterations", "1", "--population", "4",
               "--quiet", *args)
    assert done.returncode == 2 and message in done.stderr and "Traceback" not in done.stderr, done.stderr
    assert len(done.stderr.strip().splitlines()) == 1


def test_coevolve_needs_two_teams_with_a_policy_each(tmp_path):
    train_small = str(Path(__file__).parent / "missions" / "train_small.yaml")
    done = cli("swarm-evolve", train_small, "--coevolve", "--out", str(tmp_path / "run"), "--quiet")
    assert done.returncode == 2 and "exactly two" in done.stderr, done.stderr


def test_killed_coevolution_resumes_bit_for_bit(pool_run, tmp_path):
    """swarm-evolve --coevolve killed with -9 at a few moments, then resumed, ends where pool_run did."""
    reference, _ = pool_run
    out = tmp_path / "run"
    args = [MISSION, "--coevolve", "--out", str(out), "--iterations", "4", "--population", "6", "--sigma", "0.1",
            "--lr", "0.05", "--seed", "5", "--test-every", "2", "--test-episodes", "2", "--pool-prob", "0.5",
            "--pool-every", "1", "--pool-size", "2", "--pool-sampling", "recent", "--workers", "1", "--quiet"]
    exe = str(Path(sys.executable).with_name("swarm-evolve"))
    rng = random.Random(13)

    def logged() -> int:
        path = out / "blue" / "metrics.jsonl"
        return path.read_text().count("\n") if path.exists() else 0

    # The first kill comes about when the first iteration runs; each later one a random moment after the
    # resumed run has logged one more iteration, so the kills land in different iterations and writes,
    # whatever the machine's speed.
    for round_ in range(4):
        start = logged()
        process = subprocess.Popen([exe, *args, *(["--resume"] if out.exists() else [])],
                                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        deadline = time.monotonic() + 120
        while round_ and logged() <= start and process.poll() is None and time.monotonic() < deadline:
            time.sleep(0.01)
        time.sleep(rng.uniform(0.0, 0.06) + (0.0 if round_ else 1.0))  # an iteration here: ~0.1 s
        process.send_signal(signal.SIGKILL)
        process.wait()
    done = cli("swarm-evolve", *args, *(["--resume"] if out.exists() else []))
    assert done.returncode == 0, done.stderr
    for t in TEAMS:
        assert untimed(json.loads(line) for line in (out / t / "metrics.jsonl").read_text().splitlines()) == \
            untimed(json.loads(line) for line in (reference / t / "metrics.jsonl").read_text().splitlines())
        assert (out / t / "metrics.csv").read_text().count("\n") == 5
        for name in ("best.npz", "latest.npz"):
            assert np.array_equal(policy_files.load(out / t / name).params,
                                  policy_files.load(reference / t / name).params)
    with np.load(out / "checkpoint.npz") as a, np.load(reference / "checkpoint.npz") as b:
        for key in b.files:
            if key != "wall_time":
                assert np.array_equal(a[key], b[key]), key


# -- a co-evolved side does what a solo run does ----------------------------------------------------------
def test_coevolved_policies_carry_how_they_were_trained_and_tensorboard_logs_both_teams(tmp_path):
    pytest.importorskip("tensorboardX")
    from swarm_evolve import build_info, load_mission
    from swarm_evolve.mission.dump import content_hash
    from tests.train.test_telemetry import read_scalars

    out = tmp_path / "run"
    rows = Coevolver(config(out, POOL, iterations=2, workers=1), progress=False, tensorboard=True).run()
    for team, other in (("blue", "red"), ("red", "blue")):
        for name in ("best.npz", "latest.npz"):
            meta = policy_files.load(out / team / name).metadata
            assert meta["mission_sha256"] == content_hash(load_mission(MISSION)), (team, name)
            assert meta["commit"] == build_info.COMMIT and meta["algo"] == "es" and meta["team"] == team
            assert meta["settings"]["population"] == 6 and meta["settings"]["seed"] == 5
            assert meta["coevolve"] == {"opponent": other, "pool_prob": 0.5, "pool_every": 1, "pool_size": 2,
                                        "pool_sampling": "recent"}
        assert policy_files.load(out / team / "latest.npz").metadata["iterations"] == 2
        scalars = read_scalars(out / team / "tensorboard")
        assert [v for _, v in scalars["run/win_rate"]] == pytest.approx([r["win_rate"] for r in rows[team]])
        assert [v for _, v in scalars["train/median"]] == pytest.approx([r["train_median"] for r in rows[team]])


def test_a_coevolved_team_starts_from_a_file_and_takes_block_settings(pool_run, tmp_path):
    from swarm_evolve.optim.blockwise import Blockwise

    reference, _ = pool_run
    start = policy_files.load(reference / "blue" / "best.npz").params.astype(np.float64)
    run = Coevolver(config(tmp_path / "run", init={"blue": str(reference / "blue" / "best.npz")},
                           blocks={"red_net": {"algo": "cem", "sigma": 0.2}}), progress=False)
    blue, red = run.sides
    assert np.array_equal(blue.optimizer.mean, start)
    assert np.array_equal(red.optimizer.mean, policy_layout(Simulator(MISSION), "red_net").initial())
    assert blue.optimizer.name == "es" and isinstance(red.optimizer, Blockwise)
    (name, part), = red.optimizer.parts
    assert (name, part.name) == ("red_net", "cem") and np.all(part.state.sigma == 0.2)
    rows = run.run()
    assert [r["iteration"] for r in rows["red"]] == [1, 2, 3, 4]


@pytest.mark.parametrize("args, message", [
    (["--coevolve", "--init", "x.npz"], "expected TEAM=FILE"),
    (["--coevolve", "--init", "green=x.npz"], "'green' is no co-evolved team"),
    (["--coevolve", "--backend", "ray", "--deadline", "5"], "takes no --deadline"),
    (["--coevolve", "-O", "optimize={weights: [{policy: blue_net}]}"], "declares one member scored by one team"),
    (["--coevolve", "--config", "BLOCKS"], "blocks.attack: co-evolution trains the networks blue_net, red_net"),
    (["--init", "blue=x.npz", "--init", "red=y.npz"], "a solo run starts from one file"),
])
def test_what_a_coevolved_side_cannot_do_is_refused_in_one_line(tmp_path, args, message):
    blocks = tmp_path / "blocks.yaml"
    blocks.write_text("blocks: {attack: {lr: 0.1}}\n")
    args = [str(blocks) if a == "BLOCKS" else a for a in args]
    done = cli("swarm-evolve", MISSION, "--out", str(tmp_path / "run"), "--iterations", "1", "--population", "4",
               "--quiet", *args)
    assert done.returncode == 2 and message in done.stderr and "Traceback" not in done.stderr, done.stderr
    assert len(done.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "run").exists()  # refused before anything was written


def test_cli_coevolve_starts_a_team_from_a_file(pool_run, tmp_path):
    reference, _ = pool_run
    out = tmp_path / "run"
    done = cli("swarm-evolve", MISSION, "--coevolve", "--out", str(out), "--iterations", "1", "--population", "4",
               "--sigma", "0.1", "--test-every", "0", "--init", f"red={reference / 'red' / 'best.npz'}", "--quiet")
    assert done.returncode == 0, done.stderr
    assert json.loads((out / "config.json").read_text())["init"] == {"red": str(reference / "red" / "best.npz")}


def test_cli_coevolve_shows_both_teams_and_ends_with_their_files(tmp_path):
    out = tmp_path / "run"
    done = cli("swarm-evolve", MISSION, "--coevolve", "--out", str(out), "--iterations", "2", "--population", "4",
               "--sigma", "0.1", "--test-every", "2", "--test-episodes", "2", "--workers", "1")
    assert done.returncode == 0, done.stderr
    progress = done.stderr.strip().splitlines()
    assert len(progress) == 2 and all("blue: best" in line and " | red: best" in line for line in progress)
    assert all(line.count("  win ") == 2 for line in progress), progress
    rows = {t: [json.loads(line) for line in (out / t / "metrics.jsonl").read_text().splitlines()] for t in TEAMS}
    *summary, blue, red = done.stdout.strip().splitlines()  # the start-up summary first (#32 §2), then a line per team
    assert summary[0] == "swarm-evolve: co-evolution"
    trains = next(line for line in summary if line.startswith("  trains"))
    assert "team blue: " in trains and "; team red: " in trains, trains
    for team, line in (("blue", blue), ("red", red)):
        last = rows[team][-1]
        assert line.startswith(f"{team}: iteration 2, train median {last['train_median']:.4g}, win rate "
                               f"{last['win_rate']:.0%}; last test median {last['test_median']:.4g} at "
                               f"iteration 2; {out / team / 'best.npz'} from iteration 2"), line
        assert line.endswith(f"{out / team / 'latest.npz'} from iteration 2"), line

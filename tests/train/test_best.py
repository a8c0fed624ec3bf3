"""best.npz is the best mean by a stated rule: the best test median; until a test has ranked anything, the
best training median. Its metadata says which rule chose it."""

from pathlib import Path

import numpy as np

from swarm_evolve import policy as policy_files
from swarm_evolve.train import TrainConfig, Trainer
from swarm_evolve.train.coevolve import CoevolveConfig, Coevolver

MISSION = str(Path(__file__).parent / "missions" / "train_small.yaml")
TWO_TEAMS = str(Path(__file__).parents[1] / "evaluate" / "missions" / "two_policies.yaml")


def config(out, mission=MISSION, **changes) -> TrainConfig:
    values = dict(mission=mission, out=str(out), algo="es", iterations=5, population=4, sigma=0.5, lr=0.2,
                  workers=1, seed=4, test_every=10, test_episodes=2)
    values.update(changes)
    return TrainConfig(**values)


def params(path: Path) -> np.ndarray:
    return policy_files.load(path).params


def test_a_run_shorter_than_test_every_keeps_the_mean_with_the_best_training_median(tmp_path):
    rows = Trainer(config(tmp_path / "run"), progress=False).run()
    medians = [r["train_median"] for r in rows]
    assert all(r["test_median"] is None for r in rows) and len(set(medians)) > 1
    chosen = int(np.argmax(medians)) + 1  # the first iteration with the highest median
    # Neither the first mean (what best.npz held before) nor the last: only the rule picks this one.
    assert 1 < chosen < len(rows)
    # The same run stopped at that iteration: its latest mean is the one best.npz must hold.
    Trainer(config(tmp_path / "short", iterations=chosen), progress=False).run()
    assert np.array_equal(params(tmp_path / "run" / "best.npz"), params(tmp_path / "short" / "latest.npz"))
    assert policy_files.load(tmp_path / "run" / "best.npz").metadata["best"] == {
        "rule": "best training median, no test yet", "median": max(medians), "iteration": chosen}


def test_the_first_test_replaces_a_training_ranked_best_and_tests_alone_rank_after(tmp_path):
    rows = Trainer(config(tmp_path / "run", iterations=6, test_every=3), progress=False).run()
    tests = {r["iteration"]: r["test_median"] for r in rows if r["test_median"] is not None}
    assert list(tests) == [3, 6]
    chosen = 6 if tests[6] > tests[3] else 3
    Trainer(config(tmp_path / "short", iterations=chosen, test_every=3), progress=False).run()
    best = policy_files.load(tmp_path / "run" / "best.npz")
    assert np.array_equal(best.params, params(tmp_path / "short" / "latest.npz"))
    assert best.metadata["best"] == {"rule": "best test median", "median": tests[chosen], "iteration": chosen}
    # Until iteration 3 it was ranked by training medians: the short run of 2 iterations says so.
    Trainer(config(tmp_path / "two", iterations=2, test_every=3), progress=False).run()
    assert policy_files.load(tmp_path / "two" / "best.npz").metadata["best"]["rule"].startswith("best training")


def test_the_rule_survives_a_resume(tmp_path):
    """Resumed after its first test, a run still ranks by tests: it ends where one that never stopped does."""
    Trainer(config(tmp_path / "whole", iterations=6, test_every=3), progress=False).run()
    Trainer(config(tmp_path / "split", iterations=4, test_every=3), progress=False).run()
    Trainer(config(tmp_path / "split", iterations=6, test_every=3), resume=True, progress=False).run()
    whole, split = (policy_files.load(tmp_path / name / "best.npz") for name in ("whole", "split"))
    assert np.array_equal(whole.params, split.params) and whole.metadata["best"] == split.metadata["best"]


def test_each_coevolved_team_keeps_its_best_training_median_before_a_test(tmp_path):
    rows = Coevolver(CoevolveConfig(config(tmp_path / "run", mission=TWO_TEAMS)), progress=False).run()
    for team, team_rows in rows.items():
        medians = [r["train_median"] for r in team_rows]
        meta = policy_files.load(tmp_path / "run" / team / "best.npz").metadata["best"]
        assert meta == {"rule": "best training median, no test yet", "median": max(medians),
                        "iteration": int(np.argmax(medians)) + 1}, team

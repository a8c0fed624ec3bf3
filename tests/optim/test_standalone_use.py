"""The optimizers on their own (issue #32 §10): the README's loop as written, `sim.rollout` over a mapping of
(B, P) arrays with its scores as an array, and `score_vectors` on an evaluator, each in one line."""

import re
from pathlib import Path

import numpy as np
import pytest

from swarm_evolve.evaluate import LocalPool, score_vectors
from swarm_evolve.layout import policy_layout
from swarm_evolve.optim import ES, Optimizer
from swarm_evolve.sim import Simulator

ROOT = Path(__file__).resolve().parents[2]
MISSION = str(ROOT / "tests" / "train" / "missions" / "train_small.yaml")


def test_the_readme_standalone_example_runs_and_maximises(capsys):
    readme = (ROOT / "README.md").read_text()
    block = next(b for b in re.findall(r"```python\n(.*?)```", readme, re.S) if "from swarm_evolve.optim import ES" in b)
    assert "pop.members()" in block
    exec(compile(block, "README.md", "exec"), {})
    assert float(capsys.readouterr().out) < 0.1  # from |3 * 1| * sqrt(10) = 9.5: fitness went up


def test_tell_says_fitness_is_maximised():
    assert "MAXIMIZED" in Optimizer.tell.__doc__ and "ask" in Optimizer.tell.__doc__


@pytest.fixture(scope="module")
def sim():
    return Simulator(MISSION)


def test_rollout_takes_a_mapping_of_rows_and_gives_scores_as_an_array(sim):
    info = sim.policies["attack"]
    rng = np.random.default_rng(0)
    rows = rng.normal(0.0, 0.1, size=(3, info.n_params))
    seeds = [4, 5, 6]
    batch = sim.rollout({"blue": rows}, seeds)
    scores = batch.scores("blue")
    assert isinstance(scores, np.ndarray) and scores.shape == (3,) and scores.dtype == np.float64
    alone = [sim.run(seed=s, policies={"blue": r.astype(np.float32)}).teams["blue"].score for s, r in zip(seeds, rows)]
    assert scores.tolist() == alone
    listed = sim.rollout([{"blue": r} for r in rows], seeds)
    assert listed.scores("blue").tolist() == alone  # the list form gives the same, with the same method


def test_rows_that_do_not_match_the_seeds_are_an_error(sim):
    with pytest.raises(ValueError, match=r"members\['blue'\] has shape \(2, 5\); expected \(B, P\) with B = 3"):
        sim.rollout({"blue": np.zeros((2, 5))}, [1, 2, 3])
    with pytest.raises(KeyError, match="no team 'green'"):
        sim.rollout({"blue": np.zeros((1, sim.policies["attack"].n_params))}, [1]).scores("green")


def test_score_vectors_evaluates_n_vectors_on_an_evaluator(sim):
    layout = policy_layout(sim, "attack")
    rows = np.random.default_rng(1).normal(0.0, 0.1, size=(4, layout.size))
    with LocalPool({"blue": layout}, workers=1) as pool:
        fitness = score_vectors(pool, "blue", rows, seeds=[7, 8])
    expected = [np.mean(sim.rollout({"blue": np.stack([r, r])}, [7, 8]).scores("blue")) for r in rows]
    assert fitness.shape == (4,) and fitness.tolist() == expected

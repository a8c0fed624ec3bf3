"""`swarm-evolve --algo ns_es / nsr_es` on the tiny training mission: the loop tells them each sample's BC,
the archive grows by one per iteration, a run resumes bit for bit, and Ray repeats the local pool's run."""

import numpy as np
import pytest

from swarm_evolve.train import TrainConfig, Trainer
from swarm_evolve.train.run_folder import load_checkpoint
from tests.train.test_training import MISSION, untimed


def config(out, algo, **changes) -> TrainConfig:
    values = dict(mission=MISSION, out=str(out), algo=algo, iterations=2, population=4, sigma=0.1, lr=0.05,
                  workers=2, seed=3, test_every=1, test_episodes=2, options={"agents": 2})
    values.update(changes)
    return TrainConfig(**values)


@pytest.mark.parametrize("algo", ["ns_es", "nsr_es"])
def test_novelty_search_trains_and_resumes_bit_for_bit(tmp_path, algo):
    whole = Trainer(config(tmp_path / "whole", algo, iterations=3), progress=False).run()
    assert [r["iteration"] for r in whole] == [1, 2, 3] and all(np.isfinite(r["train_median"]) for r in whole)
    state = load_checkpoint(tmp_path / "whole")
    assert state["opt/archive"].shape == (3, 3) and np.all(state["opt/archive"] >= 0)  # outcome: 3 counts
    assert state["opt/agent_steps"].sum() == 3 and np.all(state["opt/agent_steps"] >= 1)  # both visited
    out = tmp_path / "resumed"
    first = Trainer(config(out, algo, iterations=1), progress=False).run()
    second = Trainer(config(out, algo, iterations=3), resume=True, progress=False).run()
    assert untimed(first + second) == untimed(whole)
    resumed = load_checkpoint(out)
    for key in resumed:
        if key != "wall_time":
            assert np.array_equal(resumed[key], state[key]), key


def test_nsr_es_on_ray_repeats_the_local_pool(ray_cluster, tmp_path):
    local = Trainer(config(tmp_path / "local", "nsr_es", workers=1), progress=False).run()
    on_ray = Trainer(config(tmp_path / "ray", "nsr_es", backend="ray"), progress=False).run()
    assert untimed(on_ray) == untimed(local)

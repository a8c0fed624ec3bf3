"""Training an int8 policy (issue #30 §3): ES needs no gradient, so a network is trained in the precision it
flies in. The mission's `precision: int8` (here as an override) reaches every worker's episodes, and the run
resumes bit for bit."""

import numpy as np

from swarm_evolve.train import TIMING_COLUMNS, TrainConfig, Trainer
from tests.conftest import MISSIONS

SMALL = str(MISSIONS / "base_attack_small.yaml")
INT8 = ("policies.0.precision=int8", "run.duration=10")


def config(out, overrides=INT8, **changes) -> TrainConfig:
    values = dict(mission=SMALL, out=str(out), iterations=2, population=4, sigma=0.05, lr=0.05, workers=2, seed=3,
                  test_every=2, test_episodes=2, overrides=overrides)
    values.update(changes)
    return TrainConfig(**values)


def untimed(rows):
    return [{k: v for k, v in row.items() if k not in TIMING_COLUMNS} for row in rows]


def test_an_int8_network_trains_and_resumes_bit_for_bit(tmp_path):
    reference = Trainer(config(tmp_path / "ref"), progress=False).run()
    first = Trainer(config(tmp_path / "run", iterations=1), progress=False).run()
    rest = Trainer(config(tmp_path / "run"), resume=True, progress=False).run()
    assert untimed(first + rest) == untimed(reference)
    one_worker = Trainer(config(tmp_path / "one", workers=1), progress=False).run()
    assert untimed(one_worker) == untimed(reference)
    # The same run in fp32 scores differently: the precision reached the workers' episodes.
    fp32 = Trainer(config(tmp_path / "fp32", overrides=INT8[1:]), progress=False).run()
    assert [r["train_mean"] for r in fp32] != [r["train_mean"] for r in reference]
    assert all(np.isfinite(r["train_mean"]) and r["update_norm"] > 0 for r in reference)

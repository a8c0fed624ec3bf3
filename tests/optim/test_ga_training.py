"""`swarm-evolve --algo ga` on the tiny training mission: it trains, its policy file holds the elite's decoded
weights, it resumes bit for bit, and Ray repeats the local pool's run (the workers rebuild the seed chains).
Neither the GA nor the novelty searches can be a blockwise run's algorithm."""

import json

import numpy as np
import pytest

from swarm_evolve import policy as policy_files
from swarm_evolve.train import ConfigError, TrainConfig, Trainer
from swarm_evolve.train.run_folder import load_checkpoint
from swarm_evolve.optim.ga import _unpack
from swarm_evolve.optim.population import make_chain_member
from tests.train.test_training import MISSION, untimed


def config(out, **changes) -> TrainConfig:
    values = dict(mission=MISSION, out=str(out), algo="ga", iterations=2, population=4, sigma=0.1, lr=0.5,
                  workers=2, seed=3, test_every=1, test_episodes=2)
    values.update(changes)
    return TrainConfig(**values)


def test_ga_trains_and_its_policy_file_holds_the_decoded_elite(tmp_path):
    out = tmp_path / "run"
    rows = Trainer(config(out), progress=False).run()
    assert [r["iteration"] for r in rows] == [1, 2] and all(np.isfinite(r["train_median"]) for r in rows)
    state = load_checkpoint(out)
    elite = _unpack(state["opt/candidates"], state["opt/candidate_lengths"])[0]
    decoded = make_chain_member(state["opt/origin"], state["opt/sigma"], elite)
    assert np.array_equal(state["opt/mean"], decoded)
    latest = policy_files.load(out / "latest.npz")
    assert np.array_equal(latest.params, decoded.astype(np.float32))
    assert json.loads((out / "config.json").read_text())["algo"] == "ga"


def test_ga_resumes_bit_for_bit(tmp_path):
    whole = Trainer(config(tmp_path / "whole", iterations=3), progress=False).run()
    out = tmp_path / "resumed"
    first = Trainer(config(out, iterations=1), progress=False).run()
    second = Trainer(config(out, iterations=3), resume=True, progress=False).run()
    assert untimed(first + second) == untimed(whole)
    a, b = load_checkpoint(out), load_checkpoint(tmp_path / "whole")
    for key in a:
        if key != "wall_time":
            assert np.array_equal(a[key], b[key]), key


def test_ga_on_ray_repeats_the_local_pool(ray_cluster, tmp_path):
    local = Trainer(config(tmp_path / "local", workers=1), progress=False).run()
    on_ray = Trainer(config(tmp_path / "ray", backend="ray"), progress=False).run()
    assert untimed(on_ray) == untimed(local)


@pytest.mark.parametrize("algo", ["ga", "ns_es", "nsr_es"])
def test_the_new_algorithms_cannot_run_blockwise(tmp_path, algo):
    from tests.train.test_blocks import config as blocks_config, mixed_mission

    with pytest.raises(ConfigError, match=f"blocks: per-block optimizers need .* got {algo}"):
        Trainer(blocks_config(mixed_mission(tmp_path), tmp_path / "run", algo=algo), progress=False)


@pytest.mark.parametrize("algo", ["ga", "ns_es", "nsr_es"])
def test_swarm_evolve_runs_the_new_algorithms(tmp_path, algo):
    from tests.train.test_training import evolve

    done = evolve(MISSION, "--algo", algo, "--population", "4", "--iterations", "2", "--workers", "2",
                  "--test-every", "1", "--test-episodes", "2", "--out", str(tmp_path / "run"), "--quiet")
    assert done.returncode == 0, done.stderr
    stored = json.loads((tmp_path / "run" / "config.json").read_text())
    from swarm_evolve.optim import OPTIMIZERS

    assert stored["algo"] == algo and (stored["sigma"], stored["lr"]) == (OPTIMIZERS[algo].DEFAULTS["sigma"],
                                                                          OPTIMIZERS[algo].DEFAULTS["lr"])
    assert len((tmp_path / "run" / "metrics.csv").read_text().splitlines()) == 3

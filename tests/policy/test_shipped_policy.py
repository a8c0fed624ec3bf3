"""The shipped policy (policies/base_attack.npz, issue #17 §3): it still flies, and better than untrained.

These fail when physics, observation or scoring changes make the file stale: retrain it then with the
command in its section of docs/results.md (metadata 'settings' and 'iterations' say what it had).
"""

import warnings
from pathlib import Path

import numpy as np
import pytest

from swarm_evolve import policy as policy_files
from swarm_evolve.evaluate import test_seeds as seeds_of_test_stream
from swarm_evolve.mission import load_mission
from swarm_evolve.mission.dump import content_hash
from swarm_evolve.sim import Simulator

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = ROOT / "policies" / "base_attack.npz"
MISSION = ROOT / "missions" / "base_attack.xml"
# Held out: training used run seed 0, whose episode and test seeds come from other SeedSequence keys.
HELD_OUT = seeds_of_test_stream(20_170, 4)


def test_metadata_says_how_it_was_trained():
    meta = policy_files.load(SHIPPED).metadata
    assert meta["mission"] == "base_attack" and meta["algo"] == "es"
    assert {"population", "sigma", "lr", "seed", "episodes_per_sample"} <= set(meta["settings"])
    assert meta["iterations"] > 0 and len(meta["commit"]) >= 40
    # The mission has not changed since the policy was trained on it.
    assert meta["mission_sha256"] == content_hash(load_mission(MISSION))


def test_a_changed_mission_warns_and_its_own_does_not():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        Simulator(MISSION).resolve_policies({"blue": SHIPPED})
    with pytest.warns(UserWarning, match="trained on another mission"):
        Simulator(MISSION, ["run.duration=100"]).resolve_policies({"blue": SHIPPED})


def test_beats_the_untrained_policy_on_held_out_seeds():
    sim = Simulator(MISSION)
    trained = sim.rollout([{"blue": SHIPPED}] * len(HELD_OUT), HELD_OUT)
    untrained = sim.rollout([None] * len(HELD_OUT), HELD_OUT)
    t = np.median([r.teams["blue"].score for r in trained])
    u = np.median([r.teams["blue"].score for r in untrained])
    assert t > u + 50.0, (t, u)  # more than one base hit's worth (50 points) above untrained in the median
    assert sum(r.teams["blue"].base_hits for r in trained) > 0

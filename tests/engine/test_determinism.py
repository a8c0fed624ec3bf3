"""An episode is a pure function of (mission, parameters, seed)."""

import numpy as np

import pytest

import swarm_evolve
from swarm_evolve import _core
from tests.conftest import MISSIONS

SMALL = MISSIONS / "base_attack_small.xml"


def test_same_seed_same_bits():
    a = swarm_evolve.Simulator(SMALL).run(seed=5, record=True)
    b = swarm_evolve.Simulator(SMALL).run(seed=5, record=True)
    assert a.teams == b.teams
    for key, value in a.replay.items():
        assert np.array_equal(value, b.replay[key]), key


def test_reusing_a_simulator_does_not_leak_state():
    sim = swarm_evolve.Simulator(SMALL)
    first = sim.run(seed=5, record=True)
    sim.run(seed=6)
    again = sim.run(seed=5, record=True)
    assert first.teams == again.teams
    assert np.array_equal(first.replay["pos"], again.replay["pos"])


def test_different_seeds_differ():
    sim = swarm_evolve.Simulator(SMALL)
    a = sim.run(seed=1, record=True)
    b = sim.run(seed=2, record=True)
    assert not np.array_equal(a.replay["pos"][0], b.replay["pos"][0])


def test_default_seed_is_the_missions():
    sim = swarm_evolve.Simulator(SMALL)
    assert sim.run().seed == sim.mission.run.seed == 1
    assert sim.run().teams == sim.run(seed=1).teams


PHYSICS = MISSIONS.parent / "tests" / "physics" / "missions"


def test_an_agent_moves_the_same_whatever_its_pack_mates():
    # The 6-DoF models integrate agents eight to a SIMD pack, each lane with its own substep count. An
    # aircraft flying alone (its pack padded with copies of itself) and the same aircraft among eight
    # others (different gusts, so different airspeeds and substep counts in the dive) take the same
    # path to the bit.
    dive = ["run.duration=30", "entities.0.spawn.x=[0, 4000]", "entities.0.spawn.z=[3000, 3000]",
            "entities.0.motion={plugin: fixed_wing_6dof, gust_std: 3}", "entities.0.controller.max_speed=150",
            "entities.0.controller.max_pitch_deg=80",
            "entities.0.autonomy={plugin: waypoints, points: [[0, 3000, 0]], speed: 150}"]
    alone = swarm_evolve.Simulator(PHYSICS / "fixed_wing.yaml", dive).run(seed=3, record=True).replay
    among = swarm_evolve.Simulator(PHYSICS / "fixed_wing.yaml", dive + ["entities.0.count=9"]).run(seed=3, record=True).replay
    assert np.array_equal(alone["pos"][:, 0], among["pos"][:, 0])
    assert np.array_equal(alone["att"][:, 0], among["att"][:, 0])
    assert not np.array_equal(among["pos"][:, 0], among["pos"][:, 1])


def test_golden_score():
    """Pins one episode's outcome; a change here is a change in simulated behaviour and must be deliberate."""
    result = swarm_evolve.Simulator(MISSIONS / "team_match_small.xml").run(seed=7)
    summary = {name: (t.kills, t.losses, t.base_hits, t.midair_collisions, t.ground_collisions, t.shots, t.hits)
               for name, t in result.teams.items()}
    assert (result.steps, summary) == GOLDEN_TEAM_MATCH_SMALL_SEED_7
    score = result.teams["blue"].score
    if _core.BUILD_ISA in GOLDEN_BLUE_SCORE:
        assert round(score, 9) == GOLDEN_BLUE_SCORE[_core.BUILD_ISA]
    else:
        # An instruction set without a pinned value: the pinned ones differ by 4.9e-9 (FMA or not, 8- or
        # 2-double Eigen packets), last-bit differences carried through 600 steps; 20 times that still
        # catches any change in behaviour, which moves the score far more.
        assert score == pytest.approx(GOLDEN_BLUE_SCORE["x86-64"], rel=0, abs=1e-7)


# Last changed with the flight-model fidelity work (issue #16): fixed_wing_6dof's drag is eq. 4.11 with
# C_Dp 0.0437, its thrust power-limited, C_L_de +0.13 and a post-stall pitch break; fixed_wing_pid has
# integrators, an alpha limiter and lateral-acceleration turn coordination; the quadrotor's actuator
# noise is 0.2%. Every aircraft flies differently, so the episode does. With the policy stage's fixed-order
# dense kernel (swarm/dense.h: inputs summed in order, one FMA per term, its own tanh) in place of Eigen's
# product, the network's outputs move in their last bits: the events stay, the score's 9th digit moves.
GOLDEN_TEAM_MATCH_SMALL_SEED_7 = (600, {"blue": (2, 3, 0, 0, 0, 6, 2), "red": (3, 2, 0, 0, 0, 11, 3)})
# The score per instruction set the engine was built for (_core.BUILD_ISA: FMA contraction and Eigen's
# packet width change the last bits, so the 9th digit): a -march=native build on AVX-512 with FMA, one on
# AVX2 with FMA (an AMD EPYC, Zen 3), and a SWARM_PORTABLE (baseline x86-64) build, which `make sanitize`
# also is. Last changed with the policy stage's rational tanh (issue #30; engine/dense_math.h, within 6 ulp
# of tanh where the Taylor-and-exp one it replaced was within 4; docs/performance.md): only the tanh moved
# the score, from 19.931085385 with FMA and 19.93108539 portable (a build with the new fp32 panels and
# tiles but the old tanh still gave 19.931085385), and the events stayed. The AVX-512 value is the AVX2
# one by construction, not measured on AVX-512: every lane of the new tanh runs the same operations and
# contractions whatever the vector width, as the rest of the engine already did (the two builds gave the
# same score before).
GOLDEN_BLUE_SCORE = {"avx512f+fma": 19.931085378, "avx2+fma": 19.931085378, "x86-64": 19.931085373}

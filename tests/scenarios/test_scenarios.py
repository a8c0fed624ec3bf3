"""The three scenarios of docs/scenarios.md run from their mission files, in both syntaxes, and show what
each is built to show: escorts of an allied team that never fire on the team they escort, three teams
that each fight both others, attackers that come in waves."""

import numpy as np
import pytest

import swarm_evolve
from tests.conftest import MISSIONS

SCENARIOS = ("escorted_strike", "free_for_all", "base_attack_large")


@pytest.mark.parametrize("name", SCENARIOS)
def test_scenario_loads_in_both_syntaxes_without_warnings(name):
    for suffix in ("xml", "yaml"):
        spec = swarm_evolve.load_mission(MISSIONS / f"{name}.{suffix}")
        assert spec.warnings == ()


def team_of(replay, rows):
    return replay["team"][rows]


def test_escorted_strike():
    result = swarm_evolve.Simulator(MISSIONS / "escorted_strike.xml").run(record=True)
    replay = result.replay
    assert list(result.groups) == ["striker", "escort", "defender", "picket"]
    shooters, targets = team_of(replay, replay["shot_shooter"]), team_of(replay, replay["shot_target"])
    # Allies never shoot each other; the escorts do fight.
    assert not np.any(np.isin(shooters, ["blue", "green"]) & np.isin(targets, ["blue", "green"]))
    # Before the fight (50 s; spawned behind, they have caught up) the escorts fly line abreast ahead of the
    # strikers' centroid: each in its lane, 40 m apart, and ahead.
    f = int(np.searchsorted(replay["t"], 50.0))
    strikers, escorts = replay["group"] == "striker", replay["group"] == "escort"
    assert replay["alive"][f, strikers].all() and replay["alive"][f, escorts].all()
    centre = replay["pos"][f, strikers].mean(axis=0)
    course = replay["vel"][f, strikers].mean(axis=0)[:2]
    course /= np.linalg.norm(course)
    rel = replay["pos"][f, escorts][:, :2] - centre[:2]
    left = rel @ np.array([-course[1], course[0]])
    assert np.all(np.abs(left - (np.arange(6) - 2.5) * 40.0) < 10.0)
    assert np.all((rel @ course > 0) & (rel @ course < 160))
    # The groups' counts add up to their teams'.
    for team, groups in (("blue", ["striker"]), ("green", ["escort"]), ("red", ["defender", "picket"])):
        for stat in ("kills", "losses", "shots", "base_hits", "survivors"):
            assert getattr(result.teams[team], stat) == sum(getattr(result.groups[g], stat) for g in groups)


def test_free_for_all_every_team_fights_both_others():
    result = swarm_evolve.Simulator(MISSIONS / "free_for_all.yaml").run(record=True)
    replay = result.replay
    shooters, targets = team_of(replay, replay["shot_shooter"]), team_of(replay, replay["shot_target"])
    assert not np.any(shooters == targets)
    pairs = set(zip(shooters.tolist(), targets.tolist()))
    assert len(pairs) >= 4  # of the six ordered pairs of enemies
    # The second waves: nobody of theirs is alive before 30 s.
    wave_rows = np.isin(replay["group"], ["blue_wave", "red_wave", "green_wave"])
    before = replay["t"] < 30.0 - 1e-9
    assert not replay["alive"][before][:, wave_rows].any() and replay["alive"][:, wave_rows].any()


def test_base_attack_large_comes_in_waves():
    result = swarm_evolve.Simulator(MISSIONS / "base_attack_large.yaml", ["run.duration=70"]).run(record=True)
    replay = result.replay
    blue = replay["team"] == "blue"
    alive_blue = replay["alive"][:, blue].sum(axis=1)
    entered = {g: np.flatnonzero(replay["alive"][:, replay["group"] == g].any(axis=1))[0]
               for g in ("wave1", "wave2", "wave3", "wave4")}
    assert replay["t"][entered["wave1"]] == 0.0
    for g, t in (("wave2", 20.0), ("wave3", 40.0), ("wave4", 60.0)):
        assert replay["t"][entered[g]] == pytest.approx(t + 0.1)  # alive in the frame after its entry step
    assert alive_blue[0] == 50 and sum(e.count for e in swarm_evolve.load_mission(
        MISSIONS / "base_attack_large.yaml").entities if e.team == "red") == 80
    # Every attacker has entered by 65 s; each is now alive or lost, none twice.
    assert result.teams["blue"].losses + result.teams["blue"].survivors == 200


def test_waiting_attackers_are_neither_alive_nor_lost():
    result = swarm_evolve.Simulator(MISSIONS / "base_attack_large.yaml", ["run.duration=30"]).run()
    blue = result.teams["blue"]
    assert blue.losses + blue.survivors == 100  # waves 1 and 2 have entered, 3 and 4 wait
    assert result.groups["wave3"].losses == 0 and result.groups["wave3"].survivors == 0

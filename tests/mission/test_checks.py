"""The checks that catch missions which would run but wreck a training run (mission/checks.py): each
error names the file, line and key and what was expected; warnings are located the same way."""

import pytest

import swarm_evolve
from swarm_evolve.cli import run as cli_run
from tests.conftest import MISSIONS, one_agent_mission


def error_of(path) -> str:
    with pytest.raises(swarm_evolve.MissionError) as info:
        swarm_evolve.load_mission(path)
    return str(info.value)


def line_of(path, needle: str) -> int:
    return next(n for n, line in enumerate(path.read_text().splitlines(), start=1) if needle in line)


def neural(**extra):
    return {"team": "blue", "count": 1, "spawn": {"x": [0, 0], "y": [0, 0], "z": [100, 100]},
            "motion": {"plugin": "simple_aircraft"}, "autonomy": {"plugin": "neural"}, **extra}


def with_policies(tree, *names):
    tree["policies"] = [{"name": n, "layers": [102, 8, 3]} for n in names]
    return tree


def test_policy_on_a_non_neural_entity(write_mission):
    path = write_mission(with_policies(one_agent_mission(policy="p"), "p"))
    message = error_of(path)
    assert message.startswith(f"{path}:{line_of(path, 'policy: p')}: entities[0].policy: policy 'p' on an entity "
                              "whose autonomy 'straight' runs no network")
    assert "expected a policy only on entities with autonomy neural or external" in message


def test_neural_entity_without_policy_when_policies_are_defined(write_mission):
    tree = with_policies(one_agent_mission(), "attack")
    tree["entities"] = [neural(policy="attack"), neural()]
    path = write_mission(tree)
    message = error_of(path)
    assert message.startswith(f"{path}:")
    assert "entities[1]: neural entity without 'policy' would run a hidden default network" in message
    assert "expected policy: one of attack" in message


def test_unused_policy_block(write_mission):
    tree = with_policies(one_agent_mission(), "attack", "spare")
    tree["entities"] = [neural(policy="attack")]
    path = write_mission(tree)
    assert error_of(path).startswith(f"{path}:{line_of(path, 'name: spare')}: policies[1].name: policy 'spare' is "
                                     "run by no entity")


@pytest.mark.parametrize("z, ground", [([-10, 50], False), ([0, 50], True)])
def test_spawn_box_below_the_ground(write_mission, z, ground):
    tree = one_agent_mission(spawn={"x": [0, 0], "y": [0, 0], "z": z})
    tree["interactions"] = [{"plugin": "ground_collision"}] if ground else []
    path = write_mission(tree)
    message = error_of(path)
    assert message.startswith(f"{path}:{line_of(path, 'z:')}: entities[0].spawn.z: spawn box reaches z = {z[0]} m")
    assert ("die in the first step" in message) == ground


def test_just_above_the_ground_is_fine(write_mission):
    tree = one_agent_mission(spawn={"x": [0, 0], "y": [0, 0], "z": [0.5, 50]})
    tree["interactions"] = [{"plugin": "ground_collision"}]
    swarm_evolve.load_mission(write_mission(tree))


@pytest.mark.parametrize("count, box, spacing, fits", [
    (2, ([0, 0], [0, 0], [100, 100]), 5, False),      # a point holds one agent
    (3, ([0, 10], [0, 0], [100, 100]), 5, True),      # a 10 m line holds exactly 3 at 5 m
    (4, ([0, 10], [0, 0], [100, 100]), 5, False),
    (200, ([0, 100], [0, 100], [100, 110]), 10, True),
    (2000, ([0, 100], [0, 100], [100, 110]), 10, False),
])
def test_min_spacing_that_cannot_fit(write_mission, count, box, spacing, fits):
    spawn = dict(zip("xyz", box))
    path = write_mission(one_agent_mission(count=count, spawn=spawn, min_spacing=spacing))
    if fits:
        swarm_evolve.load_mission(path)
        return
    message = error_of(path)
    assert message.startswith(f"{path}:{line_of(path, 'min_spacing')}: entities[0].min_spacing: {count} agents "
                              f"{spacing} m apart cannot fit the spawn box")


def test_follow_leader_must_exist(write_mission):
    path = write_mission(one_agent_mission(autonomy={"plugin": "follow", "leader_group": 3}))
    assert "entities[0].autonomy.leader_group: entity group 3 does not exist" in error_of(path)


def test_allies_must_be_other_teams(write_mission):
    tree = one_agent_mission()
    tree["teams"][0]["allies"] = ["rde"]
    message = error_of(write_mission(tree))
    assert "teams[0].allies[0]: 'rde' is not another team" in message and "(did you mean 'red'?)" in message


def warnings_of(write_mission, tree) -> tuple[str, ...]:
    return swarm_evolve.load_mission(write_mission(tree)).warnings


def test_unarmed_team_without_base_hits_warns(write_mission):
    warnings = warnings_of(write_mission, one_agent_mission())
    assert any("teams[0]: team 'blue' can neither shoot" in w for w in warnings)


def test_end_condition_that_cannot_trigger_warns(write_mission):
    tree = one_agent_mission()
    tree["run"]["end_conditions"] = ["time_limit", "team_eliminated"]
    path = write_mission(tree)
    warning = next(w for w in swarm_evolve.load_mission(path).warnings if "team_eliminated" in w)
    assert warning.startswith(f"{path}:{line_of(path, '- team_eliminated')}: run.end_conditions[1]: team_eliminated "
                              "cannot trigger")


def test_wave_after_the_end_and_team_without_enemy_warn(write_mission):
    tree = one_agent_mission(enter_time=20)
    tree["teams"][0]["allies"] = ["red"]
    warnings = warnings_of(write_mission, tree)
    assert any("entities[0].enter_time: the wave's every agent would enter at 20 s" in w for w in warnings)
    assert any("team 'blue' has no enemy" in w for w in warnings)


@pytest.mark.parametrize("name", ["base_attack_small", "team_match_small", "base_attack", "team_match"])
def test_shipped_missions_have_no_warnings(name):
    for suffix in ("xml", "yaml"):
        assert swarm_evolve.load_mission(MISSIONS / f"{name}.{suffix}").warnings == ()


def test_check_prints_agents_policies_and_warnings(capsys, write_mission):
    assert cli_run.main([str(MISSIONS / "base_attack_small.yaml"), "--check"]) == 0
    out = capsys.readouterr().out
    assert "group 0 blue.0: 10 x fixed_wing_6dof/fixed_wing_pid, autonomy neural policy attack" in out
    assert "policy attack: 102-200-200-50-3 tanh, 71003 parameters, 10 agents (blue)" in out
    assert out.rstrip().endswith("ok: 0 warning(s)")
    assert cli_run.main([str(write_mission(one_agent_mission())), "--check"]) == 0
    assert "warning: " in capsys.readouterr().out


def test_check_exits_2_on_errors(capsys, write_mission):
    path = write_mission(one_agent_mission(count=2))
    assert cli_run.main([str(path), "--check"]) == 2
    assert "min_spacing" in capsys.readouterr().err


def test_a_spacing_too_small_for_a_float_volume_bounds_no_count():
    # (1e-320 / 2)^3 underflows to 0: the bound is no bound, not a division by zero (found by the fuzzer).
    from types import SimpleNamespace

    from swarm_evolve.mission.checks import max_spaced

    box = SimpleNamespace(x=(0.0, 100.0), y=(0.0, 100.0), z=(0.0, 10.0))
    assert max_spaced(box, 1e-320) == float("inf")
    assert max_spaced(box, 1e-105) == float("inf")  # a ball above zero, a quotient past the largest float
    assert max_spaced(box, 10.0) < 10**4

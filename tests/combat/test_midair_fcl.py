"""`midair_fcl` (docs/weapons.md): collisions between the posed wireframes, swept so nothing tunnels."""

import pytest

import swarm_evolve
from tests.combat.combat_helpers import entity, mission


def pass_by(write_mission, interaction, dy=0.0, dz=0.0, speed=40.0, gap=203.0):
    """Two simple aircraft head-on along x at `speed` each, red offset by (dy, dz)."""
    blue = entity("blue", 0, 0, 100, motion="simple_aircraft", speed=speed,
                  autonomy={"plugin": "straight", "speed": speed})
    red = entity("red", gap, dy, 100 + dz, motion="simple_aircraft", heading=180, speed=speed,
                 autonomy={"plugin": "straight", "speed": speed})
    tree = mission([blue, red], duration=5, interactions=[interaction])
    return swarm_evolve.Simulator(write_mission(tree)).run(record=True)


def test_head_on_at_40_m_s_each_cannot_tunnel(write_mission):
    # 8 m of closing per 0.1 s step against 1.8 m long fuselages: only the swept, sub-sampled test sees it.
    result = pass_by(write_mission, "midair_fcl")
    assert result.teams["blue"].midair_collisions == 1 and result.teams["red"].midair_collisions == 1
    assert result.teams["blue"].survivors == 0 and result.teams["red"].survivors == 0
    # Noses (0.9 m ahead of each reference point) meet when the 203 m gap has closed to 1.8 m:
    # t = 201.2 / 80 = 2.515 s, inside the step that ends at 2.6 s.
    assert result.replay["collision_t"].tolist() == [pytest.approx(2.6)]
    # A coarse resolution (one pose sample per 8 m step) lets them pass through each other.
    coarse = pass_by(write_mission, {"plugin": "midair_fcl", "resolution": 10.0, "max_samples": 2})
    assert coarse.teams["blue"].midair_collisions == 0


def test_near_miss_5_m_lateral(write_mission):
    # Wingtips 1.45 m from each centre line: 5 m apart leaves 2.1 m of air; spheres (1.5 + 1.5) miss too.
    for interaction in ("midair_fcl", "midair_sphere"):
        assert pass_by(write_mission, interaction, dy=5.0).teams["blue"].midair_collisions == 0


@pytest.mark.parametrize("dy, dz, sphere, mesh", [
    (0.0, 1.0, True, False),   # 1 m above: the 3 m spheres overlap, but fin top 0.32 m + belly 0.1 m < 1 m
    (0.0, 0.5, True, False),
    (0.0, 0.4, True, True),    # 0.4 m: the lower one's fin (0.32 m) enters the upper fuselage (-0.1 m)
    (2.95, 0.0, True, False),  # span 2.9 m: wingtips 5 cm apart
    (2.85, 0.0, True, True),   # wingtips overlap by 5 cm
    (2.0, 0.02, True, True),   # wings 2 cm apart vertically: the 2.4 cm thick wings still meet
    (2.0, 0.03, True, False),  # 3 cm: they slide past each other
])
def test_meshes_not_spheres_decide(write_mission, dy, dz, sphere, mesh):
    assert (pass_by(write_mission, "midair_sphere", dy, dz).teams["blue"].midair_collisions == 1) == sphere
    assert (pass_by(write_mission, "midair_fcl", dy, dz).teams["blue"].midair_collisions == 1) == mesh


@pytest.mark.parametrize("dy, hit", [(1.6, True), (1.75, False)])
def test_aircraft_against_a_hovering_quadcopter(write_mission, dy, hit):
    # Wing half-span 1.45 m + quadcopter arm tip 0.25 m = 1.70 m.
    blue = entity("blue", 0, 0, 100, motion="simple_aircraft", speed=25)
    quad = entity("red", 100, dy, 100)
    tree = mission([blue, quad], duration=6, interactions=["midair_fcl"])
    result = swarm_evolve.Simulator(write_mission(tree)).run()
    assert (result.teams["red"].midair_collisions == 1) == hit


def test_same_team_switch(write_mission):
    a = entity("blue", 0, 0, 50)
    b = entity("blue", 0, 0.3, 50, min_spacing=0)  # rotor diamonds overlap
    tree = mission([a, b], duration=1, interactions=[{"plugin": "midair_fcl", "same_team": False}])
    assert swarm_evolve.Simulator(write_mission(tree)).run().teams["blue"].midair_collisions == 0
    tree = mission([a, b], duration=1, interactions=["midair_fcl"])
    assert swarm_evolve.Simulator(write_mission(tree)).run().teams["blue"].midair_collisions == 2

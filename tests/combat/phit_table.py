"""Prints docs/weapons.md's table: p_hit against range and aspect, measured through the engine.

    .venv/bin/python tests/combat/phit_table.py [trials]

Each cell runs `trials` one-step episodes (dt 1 ms) of a gunner quadcopter at the origin, nose on +x,
and one target at range d on its nose line; each episode fires exactly one shot, drawn from the shooter's
stream of that seed. The analytic column is 1 - exp(-A / A_disp) with the presented area A worked out by
hand from the wireframes (see docs/weapons.md).
"""

from __future__ import annotations

import math
import sys
import tempfile
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

import swarm_evolve  # noqa: E402
from tests.combat.combat_helpers import entity, mission, p_hit, shooter  # noqa: E402

RANGES = (10, 25, 50, 75, 100)
DT = 1e-3
# (label, motion, target heading deg, speed, hand-derived presented area m^2)
CASES = (
    ("fixed-wing, head-on", "simple_aircraft", 180.0, 15.0, 0.6438),
    ("fixed-wing, broadside", "simple_aircraft", 90.0, 15.0, 0.378),
    ("quadcopter, head-on", "simple_quadrotor", 180.0, 0.0, 0.04),
    ("quadcopter, broadside", "simple_quadrotor", 90.0, 0.0, 0.04),
    ("quadcopter, 45 deg off an arm", "simple_quadrotor", 135.0, 0.0, 0.02828),
)


def measure(tree: dict, trials: int, tmp: Path) -> float:
    path = tmp / "cell.yaml"
    path.write_text(yaml.safe_dump(tree, sort_keys=False))
    sim = swarm_evolve.Simulator(path)
    shots = hits = 0
    for seed in range(trials):
        blue = sim.run(seed=seed).teams["blue"]
        shots += blue.shots
        hits += blue.hits
    assert shots == trials, "every episode must fire exactly one shot"
    return hits / trials


def target(distance, heading, motion, speed):
    # Place it so that after the one step of motion it sits at (d, 0, 100) exactly on the nose line.
    travel = speed * DT
    x = distance + (travel if heading == 180.0 else 0.0)
    y = -travel if heading == 90.0 else 0.0
    return entity("red", x, y, 100, motion=motion, heading=heading, speed=speed, min_spacing=0)


def main(trials: int) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        print(f"p_hit (measured over {trials} shots per cell / analytic), presented_area, sigma_d 0.5 deg\n")
        print("| target | " + " | ".join(f"{d} m" for d in RANGES) + " |")
        print("|---|" + "---|" * len(RANGES))
        for label, motion, heading, speed, area in CASES:
            cells = []
            for d in RANGES:
                tree = mission([shooter(), target(d, heading, motion, speed)], duration=DT, dt=DT)
                cells.append(f"{measure(tree, trials, tmp):.3f} / {p_hit(area, d):.3f}")
            print(f"| {label} (A = {area} m²) | " + " | ".join(cells) + " |")
        cells = []
        for d in RANGES:
            tree = mission([shooter(hit_model="noisy_cone"), target(d, 180.0, "simple_quadrotor", 0.0)],
                           duration=DT, dt=DT)
            half = 0.5 * math.pi * math.exp(-d / 50.0)
            cells.append(f"{measure(tree, trials, tmp):.3f} / {math.erf(half / (0.5 * math.sqrt(2))) ** 2:.3f}")
        print("| noisy_cone, any target dead ahead | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 20000)

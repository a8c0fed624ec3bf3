"""Whether a change keeps the engine's bits: a hash of every recorded episode of the missions and of the
motion lanes' functions over 2 million inputs, saved from one build and compared in another.

    .venv/bin/python benchmarks/episode_bits.py --save before.json [--seeds 3] [MISSION ...]
    .venv/bin/python benchmarks/episode_bits.py --compare before.json

The golden test (tests/engine/test_determinism.py) pins one episode's score; a change can keep it and
still move other episodes' last bits, as vectorizing atan2 for the Euler angles did (docs/performance.md,
"The other stages, function by function"). Each episode flies the missions' seeded initial policies and
is hashed (SHA-256) over its whole replay: every agent's position, velocity and attitude at every step,
and every event. The missions default to missions/*.xml. --compare runs what the saved file lists, prints
each entry that differs, and exits with status 1 if any does. Builds for different instruction sets
(_core.BUILD_ISA) differ in the last bits by design, so compare builds for the same one.
"""

from __future__ import annotations

import hashlib
import json
import sys
from pathlib import Path

import numpy as np

from bench_cli import run
from swarm_evolve import _core
from swarm_evolve.cli.common import Parser, UserError
from swarm_evolve.mission import load_mission
from swarm_evolve.sim import Simulator

ROOT = Path(__file__).resolve().parent.parent
LANE_INPUTS = 2_000_000
SEEDS = 3  # episodes per mission that --save records by default


def lane_hashes() -> dict[str, str]:
    """Each lane function over angles all round at radii over 16 decades (atan2) or over its domain and past
    it, with the special values (zeros of either sign, infinities, NaN, subnormals) appended."""
    rng = np.random.default_rng(7)
    special = np.array([0.0, -0.0, 1.0, -1.0, np.inf, -np.inf, np.nan, 1e-320, -1e-320, 1e308])
    angle = rng.uniform(-np.pi, np.pi, LANE_INPUTS)
    radius = 10.0 ** rng.uniform(-8, 8, LANE_INPUTS)
    yy, xx = np.meshgrid(special, special)
    y = np.concatenate([radius * np.sin(angle), yy.ravel()])
    x = np.concatenate([radius * np.cos(angle), xx.ravel()])
    sine = np.concatenate([rng.uniform(-1.1, 1.1, LANE_INPUTS), special])
    turns = np.concatenate([rng.uniform(-0.5, 1.0, LANE_INPUTS), special])
    inputs = {"atan2": (y, x), "atan2_loop": (y, x), "asin": (sine, sine), "cos_2pi": (turns, turns),
              "sin_2pi": (turns, turns)}
    hashes = {}
    for name, (a, b) in inputs.items():
        try:
            hashes[f"lane {name}"] = hashlib.sha256(_core._testing.lane_function(name, a, b).tobytes()).hexdigest()
        except ValueError:  # a build from before the function had a testing hook
            hashes[f"lane {name}"] = "not in this build"
    return hashes


def episode_hash(sim: Simulator, seed: int) -> str:
    replay = sim.run(seed=seed, record=True).replay  # networks not given fly their seeded initial parameters
    digest = hashlib.sha256()
    for key in sorted(replay):
        digest.update(key.encode())
        digest.update(np.ascontiguousarray(replay[key]).tobytes())
    return digest.hexdigest()


def stored_path(mission: str) -> str:
    """A mission's path as the saved file keeps it: relative to the repository when inside it, so that a
    file saved in one clone compares in another."""
    path = Path(mission).resolve()
    return str(path.relative_to(ROOT)) if path.is_relative_to(ROOT) else str(path)


def episode_hashes(runs: dict[str, list[int]]) -> dict[str, str]:
    """{"MISSION seed S": hash} for each mission (a stored path) and its seeds."""
    hashes = {}
    for mission, seeds in runs.items():
        sim = Simulator(load_mission(ROOT / mission, []))
        for seed in seeds:
            hashes[f"{mission} seed {seed}"] = episode_hash(sim, seed)
    return hashes


def read_saved(path: str) -> dict:
    try:
        saved = json.loads(Path(path).read_text())
        if (not isinstance(saved.get("build_isa"), str) or not isinstance(saved.get("runs"), dict)
                or not isinstance(saved.get("hashes"), dict)):
            raise ValueError("expected the keys 'build_isa', 'runs' and 'hashes' that --save writes")
        for mission, seeds in saved["runs"].items():
            if not isinstance(seeds, list) or not all(type(seed) is int and seed >= 0 for seed in seeds):
                raise ValueError(f"runs.{mission}: expected a list of seeds (integers >= 0), got {seeds!r}")
    except (OSError, ValueError, AttributeError) as error:
        raise UserError(f"--compare {path}: {error}") from None
    return saved


def main() -> None:
    parser = Parser(description=__doc__.splitlines()[0])
    parser.add_argument("missions", nargs="*", help="mission files (default: missions/*.xml)")
    parser.add_argument("--seeds", type=int, help=f"episodes per mission, seeds 0 to N - 1 (default {SEEDS})")
    what = parser.add_mutually_exclusive_group(required=True)
    what.add_argument("--save", metavar="FILE.json", help="write this build's hashes")
    what.add_argument("--compare", metavar="FILE.json", help="compare this build's hashes with a --save")
    args = parser.parse_args()
    if args.seeds is not None and args.seeds < 1:
        parser.error(f"--seeds must be at least 1, got {args.seeds}")
    if args.compare and (args.missions or args.seeds is not None):
        parser.error("--compare runs the missions and seeds its file lists; missions and --seeds go with --save")
    if args.save:
        missions = args.missions or [str(p) for p in sorted((ROOT / "missions").glob("*.xml"))]
        runs = {stored_path(mission): list(range(args.seeds or SEEDS)) for mission in missions}
        hashes = {**lane_hashes(), **episode_hashes(runs)}
        Path(args.save).write_text(json.dumps({"build_isa": _core.BUILD_ISA, "runs": runs, "hashes": hashes},
                                              indent=1) + "\n")
        print(f"{len(hashes)} hashes ({_core.BUILD_ISA}) written to {args.save}")
        return
    saved = read_saved(args.compare)
    if saved["build_isa"] != _core.BUILD_ISA:
        print(f"warning: {args.compare} is from a {saved['build_isa']} build and this one is "
              f"{_core.BUILD_ISA}: their last bits differ by design")
    hashes = {**lane_hashes(), **episode_hashes(saved["runs"])}
    differ = [key for key, value in saved["hashes"].items() if hashes.get(key) != value]
    for key in differ:
        print(f"differs: {key}")
    print(f"{len(saved['hashes']) - len(differ)} of {len(saved['hashes'])} keep their bits")
    if differ:
        sys.exit(1)


if __name__ == "__main__":
    run(main)

"""What the engine can run: checks on a schema-valid mission that the engine would otherwise make itself.

The engine's own checks name neither the file, the line nor the key, and some limits (an int step
count, memory) it cannot report at all: an overflow runs a wrong episode, a failed allocation is a bare
`bad_alloc`. Checked here, each becomes a MissionError at the key that causes it.
"""

from __future__ import annotations

import math
import os

from swarm_evolve import _core
from swarm_evolve.errors import MissionError
from swarm_evolve.policy import N_OUTPUTS, OBS_SIZE, n_params

MAX_TEAMS = _core.MAX_TEAMS  # the engine's fixed-size per-team scratch arrays
MAX_STEPS = 2**31 - 1     # the engine counts steps in an int
MAX_PARAMS = 2**31 - 1    # and policy parameters too
POLICY_AUTONOMY = "neural"  # the one autonomy that runs a policy network
DEFAULT_POLICY_LAYERS = (OBS_SIZE, *_core.DEFAULT_POLICY_HIDDEN, N_OUTPUTS)  # the network of the policy named none
# Engine memory per agent: its state columns, grids, observation and event buffers, measured on the
# shipped missions with margin (about 9 KB seen). Each policy holds its parameters a few times over
# (initial, current, the caller's float64 copy) and one activation column per layer and agent.
AGENT_BYTES = 16 * 1024
PARAM_COPIES_BYTES = 4 * 4
# One recorded frame per agent: position, velocity and attitude (three doubles each) and alive (a byte);
# the engine's recorder holds them, and its Python copy doubles them while the replay is built.
FRAME_AGENT_BYTES = 9 * 8 + 1


def physical_memory() -> int | None:
    try:
        return os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        return None


def _gib(n: float) -> str:
    return f"{n / 2**30:.1f} GiB"


def recording_limit(memory: int | None = None) -> int | None:
    """The most bytes a recording may take: half this machine's memory, also the most a replay file may
    declare for swarm-replay to read it back (viz/replay.py)."""
    memory = physical_memory() if memory is None else memory
    return None if memory is None else memory // 2


def check_recording(spec, episodes: int = 1, memory: int | None = None) -> None:
    """Raises MissionError, before any episode runs, when recording `episodes` full-length episodes of `spec`
    would pass recording_limit(): the recorder grows as an episode runs, so the failure would otherwise
    come after minutes of running, or as a bare bad_alloc."""
    limit = recording_limit(memory)
    frames = math.ceil(spec.run.duration / spec.run.dt - 1e-9) + 1
    size = episodes * frames * (spec.n_agents * FRAME_AGENT_BYTES + 8)
    if limit is not None and size > limit:
        many = f"{episodes} episodes of " if episodes > 1 else ""
        where = spec.source or f"mission {spec.name}"
        raise MissionError(f"{where}: run.duration: recording {many}{spec.run.duration:g} s at dt "
                           f"{spec.run.dt:g} s of {spec.n_agents} agents would take {_gib(size)} ({frames:.3g} "
                           f"frames); expected at most {_gib(limit)}, half this machine's memory: a shorter "
                           f"run.duration, fewer agents or no recording", file=spec.source, key="run.duration")


def check_limits(ctx, spec, memory: int | None = None) -> None:
    """Raises ctx.fail(...) for the first limit `spec` exceeds; `memory` defaults to this machine's."""
    run = spec.run
    steps = math.ceil(run.duration / run.dt - 1e-9)
    if steps > MAX_STEPS:
        raise ctx.fail(("run", "duration"), f"{run.duration:g} s at dt {run.dt:g} s is {steps:.3g} steps",
                       f"at most {MAX_STEPS} steps: a shorter duration or a longer run.dt")
    if len(spec.teams) > MAX_TEAMS:
        raise ctx.fail(("teams",), f"{len(spec.teams)} teams", f"at most {MAX_TEAMS} teams")
    for i, entity in enumerate(spec.entities):
        autonomy = entity.autonomy
        if autonomy.name == "waypoints" and autonomy.params.get("mode") == "points" and not autonomy.params["points"]:
            raise ctx.fail(("entities", i, "autonomy", "points"), "no waypoints",
                           "at least one x y z point when mode is 'points'")
    for i, policy in enumerate(spec.policies):
        if n_params(policy.layers) > MAX_PARAMS:
            raise ctx.fail(("policies", i, "layers"), f"{n_params(policy.layers):.3g} parameters",
                           f"at most {MAX_PARAMS} (2^31 - 1)")
        if any(e.policy == policy.name and e.autonomy.name == POLICY_AUTONOMY for e in spec.entities):
            shape = "-".join(map(str, policy.layers))
            if policy.layers[0] != OBS_SIZE:
                raise ctx.fail(("policies", i, "layers"), f"policy '{policy.name}' has layers {shape}: its input "
                               f"must be {OBS_SIZE}", f"the observation size {OBS_SIZE} first")
            if policy.layers[-1] != N_OUTPUTS:
                raise ctx.fail(("policies", i, "layers"), f"policy '{policy.name}' has layers {shape}: its output "
                               f"must be {N_OUTPUTS}", f"{N_OUTPUTS} outputs last (a target point)")
    _check_memory(ctx, spec, physical_memory() if memory is None else memory)


def _check_memory(ctx, spec, memory: int | None) -> None:
    if memory is None:
        return
    layers_of = {p.name: p.layers for p in spec.policies}
    blame = {}  # key path -> bytes it asks for
    for i, entity in enumerate(spec.entities):
        bytes_ = entity.count * AGENT_BYTES
        if entity.autonomy.name == POLICY_AUTONOMY:
            bytes_ += entity.count * 4 * sum(layers_of.get(entity.policy, DEFAULT_POLICY_LAYERS))
        blame[("entities", i, "count")] = bytes_
    for i, policy in enumerate(spec.policies):
        blame[("policies", i, "layers")] = n_params(policy.layers) * PARAM_COPIES_BYTES
    needed = sum(blame.values())
    if needed > memory:
        key = max(blame, key=blame.get)
        raise ctx.fail(key, f"the mission needs about {_gib(needed)} of memory ({_gib(blame[key])} for this key)",
                       f"at most this machine's {_gib(memory)}")

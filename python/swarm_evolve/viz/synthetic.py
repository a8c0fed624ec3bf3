"""A small, deterministic replay for tests and examples, with no engine needed.

Two teams fly toward each other; the first team shoots (hits and misses) and kills some of the second, so
a renderer has movement, altitude changes, deaths and every event family to draw.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from swarm_evolve.replay_format import FORMAT_VERSION, typed


def make_synthetic_replay(T: int = 50, N: int = 6, seed: int = 0) -> dict[str, Any]:
    """Return a replay dict in the file layout (np.savez_compressed(path, **replay) writes a valid file).

    Agents [0, N//2) are "blue" aircraft flying +x from x=-400 m; the rest are "red" quadrotors flying -x from
    x=+400 m. Kills happen at 40% and 70% of the run, so the last frame has fewer agents alive than the first.
    """
    if T < 1 or N < 2:
        raise ValueError("make_synthetic_replay needs T >= 1 and N >= 2 (one agent per team at least)")
    rng = np.random.default_rng(seed)
    dt = 0.1
    t = np.arange(T) * dt
    n_blue = N // 2
    is_blue = np.arange(N) < n_blue

    start = np.column_stack([
        np.where(is_blue, -400.0, 400.0),
        rng.uniform(-150.0, 150.0, N),
        rng.uniform(40.0, 200.0, N),
    ])
    speed = np.where(is_blue, 25.0, -12.0)
    # Blue weaves in y and everybody climbs and descends a little, so headings and altitude colours change.
    phase = rng.uniform(0.0, 2.0 * np.pi, N)
    weave = np.where(is_blue, 30.0, 5.0)
    bob = rng.uniform(5.0, 20.0, N)  # altitude swing, bounded so long replays stay above the ground
    angle = 0.5 * t[:, None] + phase
    pos = np.empty((T, N, 3))
    vel = np.empty((T, N, 3))
    pos[:, :, 0] = start[:, 0] + speed * t[:, None]
    pos[:, :, 1] = start[:, 1] + weave * np.sin(angle)
    pos[:, :, 2] = start[:, 2] + bob * np.sin(0.2 * t[:, None] + phase)
    vel[:, :, 0] = speed
    vel[:, :, 1] = 0.5 * weave * np.cos(angle)
    vel[:, :, 2] = 0.2 * bob * np.cos(0.2 * t[:, None] + phase)
    att = np.zeros((T, N, 3))
    att[:, :, 2] = np.arctan2(vel[:, :, 1], vel[:, :, 0])
    att[:, :, 1] = np.arctan2(vel[:, :, 2], np.hypot(vel[:, :, 0], vel[:, :, 1]))

    alive = np.ones((T, N), dtype=bool)
    red = np.flatnonzero(~is_blue)
    kill_rows = [int(T * f) for f in (0.4, 0.7)][: len(red)]
    kill_killer = np.arange(len(kill_rows), dtype=np.int32) % n_blue
    kill_victim = red[: len(kill_rows)].astype(np.int32)
    for row, victim in zip(kill_rows, kill_victim):
        alive[row:, victim] = False
        pos[row:, victim] = pos[row, victim]  # the engine leaves a dead agent where it died

    # Every kill is preceded by a miss and ends with a hit, both by the killer, on the same step as the kill.
    shot_rows = [r for row in kill_rows for r in (max(row - 3, 0), row)]
    shot_shooter = np.repeat(kill_killer, 2)
    shot_target = np.repeat(kill_victim, 2)
    shot_hit = np.tile([False, True], len(kill_rows))

    team_names = ["blue", "red"]
    # The running score of the packaged metric's form: 10 points per kill, less 1e-5 per metre that each
    # team's live agents are from the other team's base.
    base = np.array([[-450.0, 0.0, 0.0], [450.0, 0.0, 0.0]])
    distance = np.linalg.norm(pos - base[np.where(is_blue, 1, 0)][None], axis=2) * alive
    kills_so_far = (t[:, None] >= (t[kill_rows] if kill_rows else np.zeros(0))[None]).sum(axis=1)
    score = np.column_stack([10.0 * kills_so_far - 1e-5 * distance[:, is_blue].sum(axis=1),
                             -1e-5 * distance[:, ~is_blue].sum(axis=1)])
    return typed({
        "t": t,
        "pos": pos,
        "vel": vel,
        "att": att,
        "alive": alive,
        "team": np.where(is_blue, "blue", "red"),
        "kind": np.where(is_blue, "simple_aircraft", "simple_quadrotor"),
        "team_names": team_names,
        "team_colour": np.array([[40, 90, 220], [220, 50, 40]], dtype=np.uint8),
        "team_base": base,
        "team_base_radius": np.array([25.0, 25.0]),
        "shot_t": t[shot_rows] if shot_rows else np.zeros(0),
        "shot_shooter": shot_shooter.astype(np.int32),
        "shot_target": shot_target.astype(np.int32),
        "shot_hit": shot_hit.astype(bool),
        "kill_t": t[kill_rows] if kill_rows else np.zeros(0),
        "kill_killer": kill_killer,
        "kill_victim": kill_victim,
        "collision_t": np.zeros(0),
        "collision_a": np.zeros(0, dtype=np.int32),
        "collision_b": np.zeros(0, dtype=np.int32),
        "collision_kind": np.zeros(0, dtype="<U6"),
        "base_hit_t": np.zeros(0),
        "base_hit_agent": np.zeros(0, dtype=np.int32),
        "base_hit_team": np.zeros(0, dtype=np.int32),
        "mission": "synthetic",
        "dt": dt,
        "format_version": FORMAT_VERSION,
        "score": score,
    })

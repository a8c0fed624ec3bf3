"""`Episode`: one episode stepped from Python, in the engine's two phases.

    ep = sim.episode(seed=3)
    while not ep.done:
        ep.observe()            # sense, observations, the policy forward
        ep.action[:] = ...      # commands for `external` agents (agents x 3)
        ep.advance()            # autonomy -> safety -> controller -> motion -> weapons -> interactions
    print(ep.result().teams)

Every array is a zero-copy view into the engine's state, read-only but `action`; rows are agents.
"""

from __future__ import annotations

import numpy as np


class Episode:
    """Made by `Simulator.episode`; `seed` is the episode's seed (the mission's when none was given)."""

    def __init__(self, sim, data, seed: int):
        self._sim = sim
        self._data = data
        self.seed = seed

    def observe(self) -> np.ndarray:
        """Runs the sense stage and the policy forward; returns the observations (agents x obs_size)."""
        self._data.step_observe()
        return self._data.obs

    def advance(self) -> None:
        """Runs the rest of the step: autonomy through the end conditions."""
        self._data.step_advance()

    def step(self) -> None:
        self.observe()
        self.advance()

    def result(self):
        """The episode's scores and statistics so far (the metric evaluated now), as an EpisodeResult."""
        raw = {"steps": self.steps, "sim_time": self.time, "teams": self._data.score(),
               "groups": self._data.group_stats()}
        return self._sim._result(self.seed, raw, 0.0)

    # The engine's state, by agent row.
    obs = property(lambda self: self._data.obs, doc="observations of observing agents (agents x obs_size)")
    policy_out = property(lambda self: self._data.policy_out, doc="network outputs of neural agents (agents x 3)")
    action = property(lambda self: self._data.action, doc="the `external` autonomy's command buffer (agents x 3)")
    pos = property(lambda self: self._data.pos, doc="positions, m, ENU (agents x 3)")
    vel = property(lambda self: self._data.vel, doc="velocities, m/s (agents x 3)")
    att = property(lambda self: self._data.att, doc="roll, pitch, yaw, rad (agents x 3)")
    alive = property(lambda self: self._data.alive)
    team = property(lambda self: self._data.team, doc="team index of each agent")
    commands = property(lambda self: self._data.commands, doc="heading, altitude, speed, target, has_target, fire")
    events = property(lambda self: self._data.events, doc="this step's (type, time, a, b, team, hit) events")
    time = property(lambda self: self._data.time)
    steps = property(lambda self: self._data.steps)
    done = property(lambda self: self._data.done)

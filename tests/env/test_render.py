"""render() draws the episode so far with the replay viewer's renderer."""

import numpy as np

from swarm_evolve.env import ParallelEnv
from swarm_evolve.viz.raster import FrameRenderer
from swarm_evolve.viz.replay import validate_replay
from swarm_evolve.viz.scene import build_scene
from tests.conftest import MISSIONS


def test_rgb_array_frames_show_the_episode_as_the_viewer_draws_it():
    env = ParallelEnv(MISSIONS / "base_attack_small.yaml", render_mode="rgb_array", render_size=(400, 300))
    env.reset(seed=2)
    first = env.render()
    assert first.shape == (300, 400, 3) and first.dtype == np.uint8
    for _ in range(30):
        env.step({agent: np.array([0.5, 0.0, 1.0]) for agent in env.agents})
    later = env.render()
    assert later.shape == first.shape and not np.array_equal(first, later)
    assert len(np.unique(later.reshape(-1, 3), axis=0)) > 10  # a drawing, not a blank


def test_the_last_frame_equals_the_viewers_frame_of_the_engines_recording():
    """Zero actions to the end are what `external` agents fly with untouched buffers, so Simulator.run on
    the env's mission records the same episode; the viewer's renderer draws its last frame identically."""
    env = ParallelEnv(MISSIONS / "base_attack_small.yaml", render_mode="rgb_array", render_size=(320, 240),
                      overrides=["run.duration=2"])
    env.reset(seed=2)
    while env.agents:
        env.step({agent: np.zeros(3) for agent in env.agents})
    replay = env.simulator.run(seed=2, record=True).replay
    scene = build_scene(validate_replay(replay))
    expected = np.asarray(FrameRenderer(scene, 320, 240).frame(scene.n_frames - 1).convert("RGB"))
    np.testing.assert_array_equal(env.render(), expected)

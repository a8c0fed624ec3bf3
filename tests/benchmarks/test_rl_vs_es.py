"""benchmarks/rl_vs_es.py's MAPPO arm (issue #28 §3): its actor's deterministic action is the engine's
network, so the engine scores MAPPO's policy exactly as it scores ES's; a few updates run through the
script's own pieces; a tiny study runs both arms and re-tabulates what it kept. Needs the rl extra."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

torch = pytest.importorskip("torch")
pytest.importorskip("tensordict")
pytest.importorskip("torchrl")

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "benchmarks"))

from mappo import GROUP, Mappo, MappoSettings, deterministic_action, export, make_actor  # noqa: E402
from rl_vs_es import MISSION, engine_scores  # noqa: E402
from swarm_evolve.env import ParallelEnv  # noqa: E402
from swarm_evolve.evaluate import LocalPool  # noqa: E402
from swarm_evolve.evaluate import test_seeds as held_out_seeds  # noqa: E402
from swarm_evolve.layout import policy_layout  # noqa: E402
from swarm_evolve.sim import Simulator  # noqa: E402

pytestmark = pytest.mark.usefixtures("torch_one_thread")
SHORT = ["run.duration=4"]  # 40 steps: episodes end inside a batch, and a blue agent or two dies


@pytest.fixture
def torch_one_thread():
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    torch.manual_seed(0)
    yield
    torch.set_num_threads(threads)


def network(overrides=()):
    sim = Simulator(MISSION, list(overrides))
    (name, info), = list(sim.policies.items())[:1]
    return sim, name, info, policy_layout(sim, name)


def a_policy(layout) -> np.ndarray:
    """The seeded initialisation moved a little: a policy that is not the one every run starts from."""
    rng = np.random.default_rng(7)
    return (layout.initial() + rng.normal(0, 0.05, layout.size)).astype(np.float32)


def env_scores(overrides, seeds, act) -> list[float]:
    """Blue's score on each seed, the env driven by act(observations (live agents, 102)) -> actions."""
    env = ParallelEnv(MISSION, controlled=(GROUP,), overrides=list(overrides))
    scores = []
    for seed in seeds:
        obs, _ = env.reset(seed=seed)
        while env.agents:
            live = env.agents
            obs, *_ = env.step(dict(zip(live, act(np.stack([obs[a] for a in live])))))
        scores.append(env.team_stats()[GROUP].score)
    return scores


def test_the_exported_actor_is_the_engine_network_and_scores_the_same():
    overrides = ["run.duration=10"]
    sim, name, info, layout = network(overrides)
    params = a_policy(layout)
    actor = make_actor(tuple(info.layers), params, -0.5)
    assert np.array_equal(export(actor), params)  # the engine's layout, both ways

    seeds = held_out_seeds(0, 3)
    with LocalPool({GROUP: layout}, 1) as pool:
        engine = engine_scores(pool, layout, export(actor), seeds)

    def engine_network(x):  # the engine's own forward pass of the exported network, on the env's observations
        return sim.model.policy_forward(name, export(actor), np.ascontiguousarray(x.T, dtype=np.float32)).T

    differences = []

    def torch_actor(x):
        action = deterministic_action(actor, x)
        differences.append(np.abs(action - engine_network(x)).max())
        return action

    # The env flown by the engine's network is the engine's episode, to the bit; the torch actor's
    # deterministic action is that network's output within float32 rounding, and scores the same.
    assert env_scores(overrides, seeds, engine_network) == engine
    assert env_scores(overrides, seeds, torch_actor) == pytest.approx(engine, abs=1e-6)
    assert 0 < len(differences) and max(differences) < 1e-5
    assert len(set(engine)) > 1  # the seeds fly different episodes


@pytest.mark.parametrize("collectors", [1, 2])
def test_a_few_mappo_updates(collectors):
    _, _, info, layout = network(SHORT)
    settings = MappoSettings(n_envs=2, steps_per_batch=50, epochs=2, minibatches=2, critic_cells=(32,))
    run = Mappo(MISSION, tuple(info.layers), layout.initial().astype(np.float32), settings, seed=0,
                overrides=SHORT, collectors=collectors)
    try:
        before = [p.detach().clone() for p in run.loss.parameters()]
        assert np.array_equal(run.policy(), layout.initial().astype(np.float32))  # ES's starting point
        for _ in range(3):
            batch = run.collect()
            terms = run.update(batch)
            assert all(np.isfinite(v) for v in terms.values())
        fresh = run.collect()  # flown by the weights of the last update, wherever it was collected
    finally:
        run.close()
    untrained = make_actor(tuple(info.layers), layout.initial().astype(np.float32), settings.init_log_std)
    with torch.no_grad():
        replayed, at_start = (actor.get_dist(fresh).log_prob(fresh[GROUP, "action"]) for actor in (run.actor, untrained))
    recorded = fresh[GROUP, "sample_log_prob"]
    assert torch.allclose(replayed, recorded, atol=1e-4)
    assert (at_start - recorded).abs().max() > 0.1  # what flying the initial weights would have recorded
    assert batch.batch_size == (2, 50)
    advantage, target = batch[GROUP, "advantage"], batch[GROUP, "value_target"]
    assert advantage.shape == (2, 50, run.n_agents, 1) and torch.isfinite(advantage).all()
    # GAE ran along each episode's time, per agent (Schulman et al. 2016, eq. 16): recomputed here from
    # the values it recorded, over the batch's second dimension.
    reward, done = batch["next", GROUP, "reward"], batch["next", GROUP, "done"].float()
    value, next_value = batch[GROUP, "state_value"], batch["next", GROUP, "state_value"]
    delta = reward + settings.gamma * (1 - done) * next_value - value
    expected = torch.zeros_like(delta)
    following = torch.zeros_like(delta[:, 0])
    for t in reversed(range(delta.shape[1])):
        following = delta[:, t] + settings.gamma * settings.lmbda * (1 - done[:, t]) * following
        expected[:, t] = following
    assert torch.allclose(advantage, expected, atol=1e-5)
    # A transition that ends an agent (its death, or its episode's end) is terminal: its value target is
    # its reward alone, nothing bootstrapped past it.
    ended = done.bool()
    assert ended.any()
    assert torch.allclose(target[ended], reward[ended], atol=1e-6)
    flown = run.flown
    assert flown.engine_steps == 4 * 2 * 50
    assert flown.episodes == 2 * (4 * 50 // 40) and len(flown.take_scores()) == flown.episodes
    assert 0 < flown.samples <= flown.engine_steps * run.n_agents
    assert any(not torch.equal(a, b) for a, b in zip(before, run.loss.parameters()))
    assert run.updates == 3 and not np.array_equal(run.policy(), layout.initial().astype(np.float32))


def study(out: Path, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(ROOT / "benchmarks" / "rl_vs_es.py"), "--minutes", "0.01",
                           "--seeds", "0", "--cores", "1", "--population", "4", "--test-episodes", "2",
                           "--final-episodes", "3", "--mappo", "n_envs=2", "steps_per_batch=20", "epochs=1",
                           "critic_cells=16", "--out", str(out), *args],
                          cwd=ROOT, capture_output=True, text=True, timeout=300)


def test_a_tiny_study_runs_both_arms_and_re_tabulates_what_it_kept(tmp_path):
    first = study(tmp_path)
    assert first.returncode == 0, first.stderr
    for arm in ("mappo", "es"):
        run = tmp_path / f"{arm}-seed0"
        assert {p.name for p in run.iterdir()} >= {"config.json", "metrics.csv", "policy.npz"}
        assert json.loads((run / "config.json").read_text())["minutes"] == 0.01
    assert not (tmp_path / "es-seed0" / "es-train" / "checkpoint.npz").exists()
    rows = (tmp_path / "mappo-seed0" / "metrics.csv").read_text().splitlines()
    assert len(rows) >= 3  # the header, the untrained policy's test point, an update
    table = (tmp_path / "table.md").read_text()
    assert "| mappo |" in table and "| es |" in table and (tmp_path / "curves.png").exists()

    metrics = (tmp_path / "es-seed0" / "metrics.csv").read_bytes()
    again = study(tmp_path)
    assert again.returncode == 0, again.stderr
    assert (tmp_path / "table.md").read_text() == table
    assert (tmp_path / "es-seed0" / "metrics.csv").read_bytes() == metrics  # read, not trained again

    other = study(tmp_path, "--es-lr", "0.002")
    assert other.returncode == 2 and "holds a finished run with other settings (settings)" in other.stderr

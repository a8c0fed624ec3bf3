"""One network per agent (issue #15): copies trainable from one vector, run as one network with a copy
count, one product per layer and copy, batched across episodes."""

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from swarm_evolve.errors import MissionError
from swarm_evolve.evaluate import EpisodeJob, EvaluationContext, ExplicitMember, run_job
from swarm_evolve.layout import mission_layout, policy_layout
from swarm_evolve.mission import load_mission
from swarm_evolve.sim import Simulator

TUNED = Path(__file__).parent / "missions" / "tuned.yaml"
P = 851  # the 102-8-3 network


@pytest.fixture(scope="module")
def per_agent(tmp_path_factory):
    path = tmp_path_factory.mktemp("m") / "per_agent.yaml"
    path.write_text(TUNED.read_text().replace("copies: per_group", "copies: per_agent"))
    sim = Simulator(path)
    return path, sim, mission_layout(sim)


def test_every_agent_has_its_own_copy_in_one_block(per_agent):
    _, sim, layout = per_agent
    assert layout.names == ("attack", "gains") and layout.size == 4 * P + 2
    start = sim.initial_params("attack").astype(np.float64)
    assert np.array_equal(layout.unflatten(layout.initial())["attack"], np.tile(start, 4))
    compiled = Simulator(layout.mission).policies["attack"]
    assert (compiled.copies, compiled.n_agents, compiled.n_params) == (4, 4, 4 * P)


def test_equal_copies_fly_as_one_shared_network(per_agent):
    _, sim, layout = per_agent
    weights = np.random.default_rng(3).normal(0.0, 0.5, P)
    gains = layout.unflatten(layout.initial())["gains"]
    copies = run_job(EvaluationContext({"blue": layout}),
                     EpisodeJob(0, "blue", ExplicitMember(np.concatenate([np.tile(weights, 4), gains])), (4, 5)))
    shared = policy_layout(Simulator(TUNED), "attack")
    one = run_job(EvaluationContext({"blue": shared}), EpisodeJob(0, "blue", ExplicitMember(weights), (4, 5)))
    assert copies.stats == one.stats


def test_each_agent_runs_its_own_copy(per_agent):
    _, _, layout = per_agent
    sim = Simulator(layout.mission)
    copies = np.random.default_rng(4).normal(0.0, 0.5, (4, P)).astype(np.float32)
    episode = sim.episode(seed=2, policies={"attack": copies.reshape(-1)})
    shared = Simulator(TUNED)  # a network of the copies' shape, to forward each copy alone
    for _ in range(3):
        obs = np.array(episode.observe())
        for row in range(4):  # blue's agents, rows 0-3: copy k is the k-th agent running the network
            alone = shared.model.policy_forward("attack", copies[row], obs[row][:, None])
            assert np.array_equal(episode.policy_out[row], alone[:, 0])
        episode.advance()


def test_a_batch_of_per_agent_members_equals_its_episodes_run_alone(per_agent):
    _, _, layout = per_agent
    sim = Simulator(layout.mission)
    rng = np.random.default_rng(5)
    members = [{"attack": rng.normal(0.0, 0.5, 4 * P).astype(np.float32)} for _ in range(3)]
    members.append(members[0])  # two episodes sharing one vector share each copy's product
    batch = sim.rollout(members, [1, 2, 3, 4])
    alone = [sim.run(seed=s, policies=m) for m, s in zip(members, [1, 2, 3, 4])]
    assert [r.to_dict()["teams"] for r in batch] == [r.to_dict()["teams"] for r in alone]


def test_a_copy_count_that_is_not_one_per_agent_is_refused(per_agent):
    _, _, layout = per_agent
    policies = tuple(dataclasses.replace(p, copies=3) for p in layout.mission.policies)
    with pytest.raises(MissionError, match="policy 'attack' has 3 copies, but 4 agents run it: one copy per agent"):
        Simulator(dataclasses.replace(layout.mission, policies=policies))


def test_the_section_accepts_per_agent_copies(per_agent):
    path, _, _ = per_agent
    assert load_mission(path).optimize.weights[0].copies == "per_agent"

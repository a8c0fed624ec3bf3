"""The bf16 policy's accuracy budget (issue #21): the largest output difference from fp32 on observations
recorded from real episodes, and the test scores of a policy run in both precisions.

    .venv/bin/python benchmarks/bf16_accuracy.py [--mission missions/base_attack.xml] [--episodes 3]
        [--every 10] [--policy FILE.npz] [--test-episodes 10]

Observations: every `--every`-th step of `--episodes` fp32 episodes (seeds 1, 2, ...), every live agent
that runs the policy. Outputs of the network (the initial parameters, or --policy) in fp32 and bf16 on
those columns: max and 99.9th percentile of |bf16 - fp32|. Scores: the same parameters on test seeds
1000, 1001, ... in each precision; per-episode score differences and the two medians.
"""

from __future__ import annotations


import numpy as np

from swarm_evolve.cli.common import Parser
from swarm_evolve import policy as policy_files
from swarm_evolve.mission import load_mission
from swarm_evolve.sim import Simulator

from bench_cli import run


def recorded_observations(sim: Simulator, name: str, params, episodes: int, every: int) -> np.ndarray:
    teams = set(sim.policies[name].teams)
    names = list(sim.model.team_names)
    runs_policy = np.array([names[t] in teams for t in sim.model.agent_team])
    columns = []
    for seed in range(1, episodes + 1):
        ep = sim.episode(seed=seed, policies={name: params})
        while not ep.done:
            obs = ep.observe()
            if ep.steps % every == 0:
                columns.append(np.array(obs)[runs_policy & np.asarray(ep.alive, dtype=bool)])
            ep.advance()
    return np.concatenate(columns).T.astype(np.float32)


def compare(precision: str, description: str) -> None:
    """The script for one precision against fp32 (bf16 here, int8 in int8_accuracy.py)."""
    parser = Parser(description=description)
    parser.add_argument("--mission", default="missions/base_attack.xml")
    parser.add_argument("--episodes", type=int, default=3)
    parser.add_argument("--every", type=int, default=10)
    parser.add_argument("--policy", default="", help="policy file (default: the seeded initial parameters)")
    parser.add_argument("--test-episodes", type=int, default=10)
    args = parser.parse_args()
    spec = load_mission(args.mission)
    sims = {p: Simulator(load_mission(args.mission, [f"policies.{i}.precision={p}" for i in range(len(spec.policies))]))
            for p in ("fp32", precision)}
    (name, info), = list(sims["fp32"].policies.items())[:1]
    params = (policy_files.load(args.policy).params if args.policy else sims["fp32"].initial_params(name))
    params = np.asarray(params, dtype=np.float32)
    kernel = next(p["kernel"] for p in sims[precision].model.policies if p["name"] == name)
    x = recorded_observations(sims["fp32"], name, params, args.episodes, args.every)
    out = {p: s.model.policy_forward(name, params, x) for p, s in sims.items()}
    diff = np.abs(out[precision] - out["fp32"])
    print(f"{args.mission}: policy '{name}' ({'file ' + args.policy if args.policy else 'initial parameters'}), "
          f"{precision} kernel {kernel}")
    print(f"  {x.shape[1]} recorded observation columns ({args.episodes} episodes, every {args.every} steps)")
    print(f"  |{precision} - fp32| of the outputs: max {diff.max():.4f}, 99.9th percentile "
          f"{np.quantile(diff, 0.999):.4f}, median {np.median(diff):.5f} (outputs in [-1, 1])")
    seeds = list(range(1000, 1000 + args.test_episodes))
    team = info.teams[0]
    scores = {p: np.array([r.teams[team].score for r in s.rollout([{name: params}] * len(seeds), seeds)])
              for p, s in sims.items()}
    d = scores[precision] - scores["fp32"]
    print(f"  test scores ({team}, {len(seeds)} episodes): median fp32 {np.median(scores['fp32']):.4f}, "
          f"{precision} {np.median(scores[precision]):.4f}; per-episode |difference| max {np.abs(d).max():.4f}, "
          f"mean {np.abs(d).mean():.4f}")


def main() -> None:
    compare("bf16", __doc__.splitlines()[0])


if __name__ == "__main__":
    run(main)

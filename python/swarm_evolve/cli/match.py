"""`swarm-match MISSION --policy blue=A.npz [--policy red=B.npz] --episodes M`: policies head to head on
held-out seeds, with wins, draws, losses, a Wilson interval on the win rate and a bootstrap interval on
the mean score margin."""

from __future__ import annotations

import json
import sys

from swarm_evolve.cli.common import (Parser, UserError, add_version, default_workers, guarded, mission_argument,
                                     workers_help)
from swarm_evolve.cli.run import policy_args


def build_parser() -> Parser:
    parser = Parser(
        prog="swarm-match", description="Play policies against each other (or one against the mission's own "
                                        "opponents) over many held-out seeds.")
    add_version(parser)
    parser.add_argument("mission", help="mission file (.xml or .yaml), or a packaged mission's name")
    parser.add_argument("--policy", dest="policies", action="append", default=[], metavar="TEAM=POLICY.npz",
                        help="a team's policy file (repeatable); the first team given is the one judged (default: none; "
                             "a team without one flies what the mission gives it)")
    parser.add_argument("--episodes", type=int, default=100, help="episodes, one per seed (default 100)")
    parser.add_argument("--workers", type=int, help=workers_help())
    parser.add_argument("--backend", choices=["local", "ray"], default="local",
                        help="who plays the episodes: processes of this machine (default) or Ray")
    parser.add_argument("--address", default="", help="ray: a running cluster, auto or HOST:PORT (default: start a "
                                                       "local Ray instance)")
    parser.add_argument("--seed", type=int, default=0, help="match seed: which held-out seeds are played (default 0)")
    parser.add_argument("--json", action="store_true", help="print one JSON object instead of a summary")
    parser.add_argument("-O", dest="overrides", action="append", default=[], metavar="KEY.PATH=VALUE",
                        help="override a mission value (repeatable; default: none)")
    return parser


def summary(report) -> str:
    lo, hi = report.win_rate_ci
    mlo, mhi = report.margin_ci
    vs = ", ".join(f"{team}: {what}" for team, what in report.opponents.items())
    lines = [f"mission {report.mission}  {report.episodes} episodes (match seed {report.seed})",
             f"judged team {report.team}; against {vs}",
             f"{report.team}: {report.wins} wins, {report.draws} draws, {report.losses} losses; "
             f"win rate {report.win_rate:.3f} (95 % Wilson {lo:.3f} to {hi:.3f})",
             f"mean score margin {report.margin_mean:+.4g} (95 % bootstrap {mlo:+.4g} to {mhi:+.4g})",
             f"{'team':<10}{'score':>10}{'kills':>8}{'losses':>8}{'base hits':>11}   (means per episode)"]
    for team, t in report.teams.items():
        lines.append(f"{team:<10}{t['score']:>10.4g}{t['kills']:>8.2f}{t['losses']:>8.2f}{t['base_hits']:>11.2f}")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)

    def body() -> int:
        from swarm_evolve.evaluate import EvaluatorError
        from swarm_evolve.match import MatchError, play_match
        from swarm_evolve.policy import PolicyError

        try:
            policies, member = policy_args(args.policies)
            if member:
                raise UserError(f"--policy {member}: a match plays team policies (TEAM=POLICY.npz), not a member "
                                "file of a whole layout")
            workers = default_workers() if args.workers is None else args.workers
            report = play_match(mission_argument(args.mission), policies, args.episodes, workers, args.seed,
                                args.overrides, args.backend, args.address)
        except (MatchError, PolicyError, EvaluatorError) as error:
            raise UserError(str(error)) from None
        print(json.dumps(report.to_dict()) if args.json else summary(report))
        return 0

    return guarded(body)


if __name__ == "__main__":
    sys.exit(main())

"""`swarm-run MISSION`: run one episode and report what happened."""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path

from swarm_evolve.cli.common import (Parser, UserError, add_version, check_input_file, guarded, interruptible,
                                     mission_argument)
from swarm_evolve.cli.replay import add_drawing_options
from swarm_evolve.registry import KINDS


def build_parser() -> Parser:
    parser = Parser(prog="swarm-run", description="Run one episode of a mission.")
    parser.add_argument("mission", nargs="?",
                        help="mission file (.xml or .yaml), or the name of a packaged one (see --list-missions)")
    parser.add_argument("--seed", type=int, default=None, help="episode seed (default: the mission's run.seed)")
    parser.add_argument("--json", action="store_true", help="print one JSON object instead of a summary")
    parser.add_argument("--record", metavar="REPLAY.npz", help="save the episode's replay (default: not saved)")
    parser.add_argument("--render", metavar="OUT.gif|.mp4|.html|.acmi",
                        help="draw the episode, or write it for Tacview (see swarm-replay); with --fps, --every, --size "
                             "(default: not drawn)")
    add_drawing_options(parser)
    parser.add_argument("-O", dest="overrides", action="append", default=[], metavar="KEY.PATH=VALUE",
                        help="override a mission value, e.g. -O run.duration=60 (repeatable; default: none)")
    parser.add_argument("--policy", dest="policies", action="append", default=[], metavar="TEAM=POLICY.npz",
                        help="run a team's neural entities (or a named policy) on a policy file (repeatable); "
                             "a member file (a trained layout's best.npz) is given alone, without TEAM= (default: none, so "
                             "networks fly their seeded initial weights)")
    parser.add_argument("--list-plugins", nargs="?", const="all", metavar="KIND",
                        help=f"list every plugin and its parameters, or those of one kind: {', '.join(KINDS)} (default: all kinds)")
    parser.add_argument("--list-missions", action="store_true", help="list the missions that ship with the package")
    add_version(parser)
    parser.add_argument("--check", action="store_true",
                        help="validate and compile only: print the agents, the policies and every warning")
    return parser


def summary(result) -> str:
    lines = [f"mission {result.mission}  seed {result.seed}  steps {result.steps}  "
             f"sim {result.sim_time:.1f} s  wall {result.wall_time:.3f} s"]
    width = max(10, 2 + max(map(len, [*result.teams, *result.groups])))
    header = f"{'team':<{width}}{'score':>10}{'kills':>7}{'losses':>8}{'base':>6}{'ground':>8}{'midair':>8}" \
             f"{'shots':>7}{'hits':>6}{'alive':>7}"
    lines.append(header)
    for name, s in result.teams.items():
        lines.append(_row(name, s, width))
    # Per-group rows only where some team has several groups: otherwise they repeat the team rows.
    if len(result.groups) > len(result.teams):
        lines.append(f"{'group':<{width}}" + header[width:])
        lines.extend(_row(name, s, width) for name, s in result.groups.items())
    lines.append("score: the mission's metric; kills: enemies shot down; losses: own agents lost (any cause);\n"
                 "base: hits on an enemy base; ground, midair: own agents lost in collisions; shots, hits: fired "
                 "and hit; alive: at the end")
    failed = sum(s.nonfinite for s in result.teams.values())
    if failed:
        lines.append(f"warning: {failed} agent(s) removed because their state became non-finite")
    return "\n".join(lines)


def _row(name: str, s, width: int) -> str:
    return (f"{name:<{width}}{s.score:>10.3f}{s.kills:>7}{s.losses:>8}{s.base_hits:>6}{s.ground_collisions:>8}"
            f"{s.midair_collisions:>8}{s.shots:>7}{s.hits:>6}{s.survivors:>7}")


def check_report(sim) -> str:
    """`--check`: what the compiled mission holds (groups, policies) and every warning."""
    spec = sim.mission
    lines = [f"mission {spec.name}: {sim.n_agents} agents, {len(spec.teams)} teams, "
             f"{spec.run.duration:g} s at dt {spec.run.dt:g} s"]
    for t in spec.teams:
        allies = f"  allies {', '.join(t.allies)}" if t.allies else ""
        lines.append(f"team {t.name}: base {' '.join(f'{c:g}' for c in t.base)} radius {t.base_radius:g}{allies}")
    for i, e in enumerate(spec.entities):
        parts = [f"group {i} {e.name}: {e.count} x {e.motion.name}/{e.controller.name}",
                 f"autonomy {e.autonomy.name}" + (f" policy {e.policy}" if e.policy else "")]
        if e.safety:
            parts.append("safety " + " then ".join(s.name for s in e.safety))
        parts.append(f"weapon {e.weapon.name}" if e.weapon else "unarmed")
        if e.enter_time or e.enter_rate:
            rate = f" then {e.enter_rate:g}/s" if e.enter_rate else ""
            parts.append(f"enters at {e.enter_time:g} s{rate}")
        lines.append(", ".join(parts))
    for info in sim.policies.values():
        lines.append(f"policy {info.name}: {info.shape} {info.activation}, {info.n_params} parameters, "
                     f"{info.n_agents} agents ({', '.join(info.teams)})")
    if spec.optimize is not None:
        from swarm_evolve.layout import mission_layout

        layout = mission_layout(sim)
        who = f", fitness of team {spec.optimize.team}" if spec.optimize.team else ""
        lines.append(f"optimize: trains {layout.describe()}, {layout.size} parameters in all{who}")
    flying = {e.team for e in spec.entities if e.count > 0}
    warnings = list(spec.warnings) + [f"team {t.name} has no agents: no entity group of it has a count above 0"
                                      for t in spec.teams if t.name not in flying]
    lines.extend(f"warning: {w}" for w in warnings)
    lines.append(f"ok: {len(warnings)} warning(s)")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)

    def body() -> int:
        from swarm_evolve import registry
        from swarm_evolve.sim import Simulator

        from swarm_evolve.mission.catalog import describe

        if args.list_plugins:
            print(registry.describe(None if args.list_plugins == "all" else plugin_kind(args.list_plugins)))
            return 0
        if args.list_missions:
            print(describe())
            return 0
        if not args.mission:
            raise UserError("no mission file given; usage: swarm-run MISSION [--seed S] [--json] ... "
                            "(MISSION: a file, or a name from swarm-run --list-missions)")
        if args.seed is not None and not 0 <= args.seed < 2**64:
            raise UserError(f"--seed must be in [0, 2**64), got {args.seed}")
        if args.record:
            check_output(args.record, "--record")
        if args.render:
            from swarm_evolve.viz.errors import RenderError
            from swarm_evolve.viz.render import SUPPORTED, parse_size

            check_output(args.render, "--render", SUPPORTED)
            try:  # before the episode runs
                if args.size:
                    parse_size(args.size)
            except RenderError as error:
                raise UserError(f"--size: {error}") from None
        elif args.size or args.fps or args.every != 1:
            raise UserError("--fps, --every and --size draw the episode: give them with --render OUT")
        sim = Simulator(mission_argument(args.mission), args.overrides)
        if args.check:
            print(check_report(sim))
            return 0
        for warning in sim.mission.warnings:
            print(f"warning: {warning}", file=sys.stderr)
        from swarm_evolve.policy import PolicyError

        policies, member = policy_args(args.policies)
        try:  # run() loads and checks the files: a missing, damaged or misfitting one exits 2
            if member:
                sim, held = member_simulator(sim, member)
                clash = sorted(held.keys() & policies.keys())
                if clash:
                    raise UserError(f"--policy {clash[0]}=... sets a network the member file {member} holds")
                policies = {**held, **policies}
            result = interruptible(lambda: sim.run(seed=args.seed, policies=policies,
                                                   record=bool(args.record or args.render)))
        except PolicyError as error:
            raise UserError(str(error)) from None
        if args.record:
            result.save_replay(args.record)
        if args.render:
            render(result, args)
        if args.json:
            print(json.dumps(result.to_dict()))
        else:
            print(summary(result))
        for path in (args.record, args.render):  # on stderr with --json, whose stdout is one JSON object
            if path:
                print(f"wrote {path}", file=sys.stderr if args.json else sys.stdout)
        return 0

    return guarded(body)


def policy_args(items: list[str]) -> tuple[dict, str]:
    """`--policy TEAM=path` values as {team: path}, and the one member file given without TEAM= (or "");
    a malformed option is a UserError."""
    from swarm_evolve.layout.files import is_member_file

    out, member = {}, ""
    for item in items:
        if "=" not in item and os.path.lexists(item):
            check_input_file(item, "--policy")  # a pipe would block the archive reader
        if "=" not in item and is_member_file(item):
            if member:
                raise UserError(f"--policy given two member files ({member}, {item}); a member is the whole layout")
            member = item
            continue
        team, sep, path = item.partition("=")
        if not sep or not team or not path:
            raise UserError(f"--policy needs TEAM=POLICY.npz or a member file, got '{item}'")
        if is_member_file(path):
            raise UserError(f"--policy {item}: {path} is a member file (a trained layout, all its teams' networks "
                            f"and gains), not one team's policy; give it alone: --policy {path}")
        if team in out:
            raise UserError(f"--policy given twice for '{team}'")
        out[team] = path
    return out, member


def plugin_kind(kind: str) -> str:
    if kind in KINDS:
        return kind
    import difflib

    close = difflib.get_close_matches(kind, KINDS, n=1)
    hint = f" (did you mean '{close[0]}'?)" if close else ""
    raise UserError(f"--list-plugins {kind}: no such plugin kind{hint}; expected one of {', '.join(KINDS)}")


def member_simulator(sim, path: str):
    """The mission a member file runs on (its network copies split out, its gains put in) and its networks."""
    from swarm_evolve.layout import mission_layout, with_gains
    from swarm_evolve.layout.files import load_member
    from swarm_evolve.sim import Simulator

    if sim.mission.optimize is None:
        raise UserError(f"--policy {path}: a member file holds a trained layout, but mission {sim.mission.name} "
                        f"declares none (it has no optimize section); give its networks as TEAM=POLICY.npz")
    layout = mission_layout(sim)
    vector = load_member(path, layout)  # PolicyError naming both layouts when it does not fit
    mission = with_gains(layout.mission, layout.gain_values(vector)) if layout.has_gains else layout.mission
    return Simulator(mission), layout.policies(vector)


def check_output(path: str, flag: str, suffixes: tuple[str, ...] = ()) -> None:
    """Refuses an output path the episode's result could not be written to, before the episode runs."""
    out = Path(path)
    if suffixes and out.suffix.lower() not in suffixes:
        raise UserError(f"{flag} {path}: unsupported extension '{out.suffix}'; expected one of {', '.join(suffixes)}")
    if out.is_dir():
        raise UserError(f"{flag} {path}: is a folder; expected a file name")
    folder = out.parent
    if not folder.is_dir():
        raise UserError(f"{flag} {path}: folder {folder} does not exist; create it first")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise UserError(f"{flag} {path}: folder {folder} is not writable")


def render(result, args) -> None:
    from swarm_evolve import viz

    try:
        viz.render(result.replay, args.render, fps=args.fps, every=args.every, size=args.size)
    except (viz.ReplayError, viz.RenderError) as error:
        raise UserError(str(error)) from None


if __name__ == "__main__":
    sys.exit(main())

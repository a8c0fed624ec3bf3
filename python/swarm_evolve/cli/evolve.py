"""`swarm-evolve`: train a mission's policy with ES, CEM or GASS; `swarm-evolve plot` draws the curves."""

from __future__ import annotations

import os
import sys

from swarm_evolve.cli.common import Parser, UserError, add_version, check_input_file, guarded, mission_argument

_KEYS = ("algo", "iterations", "population", "sigma", "lr", "workers", "out", "seed", "episodes_per_sample",
         "test_every", "test_episodes", "policy", "team", "backend", "address", "deadline")


def _defaults(key: str) -> str:
    from swarm_evolve.optim import OPTIMIZERS

    return ", ".join(f"{name} {cls.DEFAULTS[key]:g}" for name, cls in OPTIMIZERS.items())


def _default(key: str) -> str:
    """A training setting's default as --help shows it: TrainConfig's, the one source of it."""
    import dataclasses

    from swarm_evolve.train import TrainConfig

    field = next(f for f in dataclasses.fields(TrainConfig) if f.name == key)
    return f"default {field.default}"


def resumable_flags() -> str:
    """The settings `--resume` may change, as flags: the same list as the error that refuses the others."""
    from swarm_evolve.train import TrainConfig

    return ", ".join(f"--{key.replace('_', '-')}" for key in TrainConfig.RESUMABLE if key not in ("out", "mission"))


def _algorithm_options() -> str:
    """Every algorithm's keyword options with their defaults, for --help's epilog."""
    import inspect

    from swarm_evolve.optim import OPTIMIZERS
    from swarm_evolve.optim.base import option_names

    lines = ["algorithm options (--option KEY=VALUE) and their defaults:"]
    for name, cls in OPTIMIZERS.items():
        params = inspect.signature(cls.__init__).parameters
        shown = [f"{k}={params[k].default!r}" for k in option_names(cls)
                 if k not in ("population", "sigma", "lr") and params[k].default is not inspect.Parameter.empty]
        lines.append(f"  {name}: {', '.join(shown) or 'none'}")
    return "\n".join(lines)


def build_parser() -> Parser:
    from swarm_evolve.cli.common import workers_help

    # One usage for both spellings: `swarm-evolve train MISSION` and the default `swarm-evolve MISSION`.
    prog = "swarm-evolve [train]"
    parser = Parser(
        prog=prog, description="Train a mission's policy (plot curves with: swarm-evolve plot RUN... --out F)",
        epilog=_algorithm_options())
    parser.add_argument("mission", nargs="?", help="mission file (.xml or .yaml), or a packaged mission's name "
                                                   "(see swarm-run --list-missions)")
    parser.add_argument("--out", metavar="FOLDER", help="run folder, e.g. runs/NAME (required: here or in --config)")
    parser.add_argument("--config", help="YAML file with the same keys as these options (options override it; "
                                         "default: none)")
    parser.add_argument("--algo", choices=["es", "cem", "gass", "ga", "ns_es", "nsr_es", "sep_cma"], help=f"optimizer ({_default('algo')})")
    parser.add_argument("--iterations", type=int, help=f"total iterations, also when resuming "
                                                       f"({_default('iterations')})")
    parser.add_argument("--population", type=int, help=f"samples per iteration N ({_default('population')})")
    parser.add_argument("--sigma", type=float,
                        help=f"sampling standard deviation, initial for cem and gass; ga: mutation power "
                             f"(default: {_defaults('sigma')})")
    parser.add_argument("--lr", type=float, help=f"es, ns_es, nsr_es: Adam step; cem: smoothing s in (0, 1]; gass: natural-gradient "
                                                 f"step; ga: truncation fraction T/N in (0, 1]; sep_cma: mean rate "
                                                 f"(default: {_defaults('lr')})")
    parser.add_argument("--workers", type=int, help=workers_help())
    parser.add_argument("--backend", choices=["local", "ray"], help="who runs the episodes: processes of this "
                                                                    f"machine (local) or Ray ({_default('backend')})")
    parser.add_argument("--address", help="ray: a running cluster, auto or HOST:PORT (default: start a local "
                                           "Ray instance)")
    parser.add_argument("--deadline", type=float, metavar="SECONDS",
                        help="ray: an iteration goes on without the episodes not done after SECONDS "
                             "(at most half of them; the skipped fraction is logged; default 0: wait for all)")
    parser.add_argument("--seed", type=int, help=f"run seed ({_default('seed')})")
    parser.add_argument("--episodes-per-sample", dest="episodes_per_sample", type=int,
                        help=f"episodes per sample m ({_default('episodes_per_sample')})")
    parser.add_argument("--test-every", dest="test_every", type=int,
                        help=f"test the mean every K iterations, 0: never ({_default('test_every')})")
    parser.add_argument("--test-episodes", dest="test_episodes", type=int,
                        help=f"episodes per test ({_default('test_episodes')})")
    parser.add_argument("--policy", metavar="BLOCK",
                        help="name of the policy network to train, not a file (to start from a policy file, use "
                             "--init); default: the mission's only one; a mission with an optimize section "
                             "declares its own member")
    parser.add_argument("--team", help="team whose score is the fitness (default: the one running the policy)")
    parser.add_argument("--init", action="append", metavar="[TEAM=]POLICY.npz",
                        help="start from this policy or member file (e.g. a best.npz); with --coevolve, "
                             "TEAM=FILE, once per team that does not start from scratch (default: none, so every "
                             "side starts from its layout's seeded initialisation)")
    parser.add_argument("--option", action="append", default=[], metavar="KEY=VALUE",
                        help="algorithm option, e.g. --option elite_frac=0.1 (repeatable; defaults below)")
    coevolve = parser.add_argument_group("co-evolution", "train both teams' policies at once (paper Sec. IV-B)")
    coevolve.add_argument("--coevolve", action="store_true", default=None,
                          help="each team's policy has its own optimizer; sample i of one team plays sample i "
                               "of the other; the run folder gets one subfolder per team")
    coevolve.add_argument("--pool-prob", dest="pool_prob", type=float,
                          help="probability p that a sample plays a past opponent from the pool (default 0: none)")
    coevolve.add_argument("--pool-every", dest="pool_every", type=int,
                          help="a snapshot of each team's mean joins its pool every K iterations (default 5)")
    coevolve.add_argument("--pool-size", dest="pool_size", type=int, help="snapshots kept per team (default 10)")
    coevolve.add_argument("--pool-sampling", dest="pool_sampling", choices=["uniform", "recent"],
                          help="which snapshot a pool game plays: uniform, or recent-weighted (default uniform)")
    parser.add_argument("--resume", action="store_true",
                        help=f"continue the run in --out with its settings; only {resumable_flags()} may be "
                             f"given to change")
    parser.add_argument("--quiet", action="store_true", help="no start-up summary and no progress bar")
    parser.add_argument("--tensorboard", action="store_true",
                        help="also log every metrics column for TensorBoard in OUT/tensorboard "
                             "(needs the tensorboard extra: pip install 'swarm-evolve[tensorboard]')")
    add_version(parser)
    parser.add_argument("-O", dest="overrides", action="append", default=[], metavar="KEY.PATH=VALUE",
                        help="override a mission value (repeatable; default: none)")
    return parser


def _options(items: list[str]) -> dict:
    import yaml

    from swarm_evolve.mission.yaml_text import load_value

    out = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key:
            raise UserError(f"--option {item}: expected KEY=VALUE")
        try:
            out[key.strip()] = load_value(value)
        except yaml.YAMLError as error:
            problem = getattr(error, "problem", None) or "not a YAML value"
            raise UserError(f"--option {item}: {problem}; expected KEY=VALUE with a number, a word or a [list]") from None
    return out


_COEVOLVE_KEYS = ("coevolve", "pool_prob", "pool_every", "pool_size", "pool_sampling")
_CONFIG_BYTES = 1 << 20  # a config is a few lines of settings
# The most each integer setting may be, checked before anything is written to the run folder: a seed is
# an unsigned 64-bit engine seed, and a population or an episode count past these is no run that ends
# (10^20 samples failed in the first ask, leaving a run folder that could neither resume nor start again).
_INT_LIMITS = {"seed": 2**64 - 1, "population": 10**7, "iterations": 10**9, "episodes_per_sample": 10**6,
               "test_episodes": 10**6, "test_every": 10**9, "workers": 10**5}


def _config_file(path: str, read_yaml) -> dict:
    """--config's settings; what is not a small regular UTF-8 text file is refused before YAML reads it."""
    if not os.path.lexists(path):
        return read_yaml(path)  # which says it cannot read the file
    check_input_file(path, "--config")
    with open(path, "rb") as f:
        data = f.read(_CONFIG_BYTES + 1)
    if len(data) > _CONFIG_BYTES:
        raise UserError(f"--config {path}: larger than {_CONFIG_BYTES // 2**20} MiB; expected a YAML file of settings")
    try:
        data.decode("utf-8")
    except UnicodeDecodeError as error:
        raise UserError(f"--config {path}: byte 0x{data[error.start]:02x} at offset {error.start} is not UTF-8 "
                        f"text; expected a YAML file of settings") from None
    try:
        return read_yaml(path)
    except RecursionError:
        raise UserError(f"--config {path}: nested too deep; expected a mapping of settings") from None


def _check_sizes(values: dict, source: str) -> None:
    for key, most in _INT_LIMITS.items():
        value = values.get(key)
        if isinstance(value, int) and not isinstance(value, bool) and value > most:
            shown = f"{len(str(value))}-digit integer" if value >= 10**15 else str(value)
            raise UserError(f"{source}: {key}: {shown} is out of range; expected at most {most}")


def _init(items: list[str], coevolve: bool):
    """--init: one file for a solo run; TEAM=FILE per team for co-evolution."""
    if not coevolve:
        if len(items) > 1:
            raise UserError(f"--init given {len(items)} times; a solo run starts from one file")
        return items[0]
    inits = {}
    for item in items:
        team, sep, path = item.partition("=")
        if not sep or not team or not path:
            raise UserError(f"--init {item}: --coevolve starts each team on its own; expected TEAM=FILE")
        inits[team] = path
    return inits


def _coevolve(config, pool_values: dict, args) -> int:
    from swarm_evolve.cli.summary import coevolver_summary
    from swarm_evolve.train.coevolve import CoevolveConfig, Coevolver
    from swarm_evolve.train.opponent_pool import PoolConfig

    pool = PoolConfig(**{key[len("pool_"):]: value for key, value in pool_values.items()})
    coevolver = Coevolver(CoevolveConfig(config, pool), resume=args.resume, progress=not args.quiet,
                          tensorboard=args.tensorboard)
    if not args.quiet:
        print(coevolver_summary(coevolver, args.resume), flush=True)
    return _report(coevolver, any(coevolver.run().values()), config)


def _report(training, trained: bool, config) -> int:
    """The last lines: each side's scores, last test and policy files, or why nothing was trained."""
    if trained:
        print("\n".join(training.summary()))
    else:
        asked = "" if training.iteration == config.iterations else f" (--iterations {config.iterations})"
        print(f"{config.out} already has {training.iteration} iterations{asked}; nothing to do")
    return 0


def resume_command(out: str, tensorboard: bool) -> str:
    """The command that continues an interrupted run: its folder's config.json holds every setting but
    the logging ones."""
    import shlex

    return f"swarm-evolve --resume --out {shlex.quote(out)}" + (" --tensorboard" if tensorboard else "")


def train_main(argv: list[str]) -> int:
    args = build_parser().parse_args(argv)
    started: list[str] = []  # the run folder, once the run has written its settings there

    def body() -> int:
        from swarm_evolve.cli.summary import trainer_summary
        from swarm_evolve.evaluate import EvaluatorError
        from swarm_evolve.policy import PolicyError
        from swarm_evolve.train import ConfigError, TrainError, Trainer
        from swarm_evolve.train.config import from_mapping, read_yaml, resume_values
        from swarm_evolve.train.run_folder import RunFolderError

        try:
            values = _config_file(args.config, read_yaml) if args.config else {}
        except ConfigError as error:
            raise UserError(str(error)) from None
        if args.mission:
            values["mission"] = mission_argument(args.mission)
        for key in _KEYS:
            if getattr(args, key) is not None:
                values[key] = getattr(args, key)
        if args.overrides:
            values["overrides"] = list(values.get("overrides") or []) + args.overrides
        if args.option:
            values["options"] = {**(values.get("options") or {}), **_options(args.option)}
        for key in _COEVOLVE_KEYS:
            if getattr(args, key) is not None:
                values[key] = getattr(args, key)
        coevolve = {key: values.pop(key) for key in _COEVOLVE_KEYS if key in values}
        _check_sizes(values, args.config or "swarm-evolve")
        try:
            if args.resume and values.get("out"):
                values = resume_values(values, values["out"])
                # A co-evolution run's config.json holds its pool settings too; those given now win.
                coevolve = {**{key: values.pop(key) for key in _COEVOLVE_KEYS if key in values}, **coevolve}
            if args.init:
                values["init"] = _init(args.init, bool(coevolve.get("coevolve")))
            config = from_mapping(values, args.config or "swarm-evolve")
            started.append(config.out)
            if coevolve.pop("coevolve", False):
                return _coevolve(config, coevolve, args)
            if coevolve:
                raise UserError(f"{', '.join(sorted(coevolve))}: the opponent pool is part of --coevolve")
            trainer = Trainer(config, resume=args.resume, progress=not args.quiet, tensorboard=args.tensorboard)
            if not args.quiet:
                print(trainer_summary(trainer, args.resume), flush=True)
            return _report(trainer, bool(trainer.run()), config)
        except (ConfigError, TrainError, PolicyError, RunFolderError, EvaluatorError) as error:
            raise UserError(str(error)) from None

    def resume_hint() -> str:
        from pathlib import Path

        from swarm_evolve.train.run_folder import CONFIG

        if started and (Path(started[0]) / CONFIG).exists():
            return f"continue with: {resume_command(started[0], args.tensorboard)}"
        return ""

    return guarded(body, resume_hint)


def plot_parser(prog: str = "swarm-evolve plot") -> Parser:
    parser = Parser(prog=prog, description="Draw learning curves (paper Fig. 4; both teams of "
                                     "co-evolution runs, as in Fig. 6).")
    parser.add_argument("runs", nargs="+", help="run folders")
    parser.add_argument("--out", required=True, help="image file, e.g. curves.png")
    parser.add_argument("--label", action="append",
                        help="legend label per run (default: its algorithm and settings, from config.json)")
    parser.add_argument("--x", choices=["episodes", "iteration"], default="episodes",
                        help="x axis (default episodes, so runs of different populations compare at equal cost)")
    return parser


def plot_main(argv: list[str]) -> int:
    args = plot_parser().parse_args(argv)

    def body() -> int:
        from swarm_evolve.train.plot import PlotError
        from swarm_evolve.train.run_folder import RunFolderError

        if args.label and len(args.label) != len(args.runs):
            raise UserError(f"{len(args.label)} --label for {len(args.runs)} runs")
        try:
            print(f"wrote {_plot(args.runs, args.out, args.label, args.x)}")
        except (PlotError, RunFolderError) as error:
            raise UserError(str(error)) from None
        return 0

    return guarded(body)


def _plot(runs: list[str], out: str, labels: list[str] | None, x: str):
    """Co-evolution run folders get the two-team figure (paper Fig. 6); others the learning curves."""
    from swarm_evolve.train.coevolve import is_coevolution
    from swarm_evolve.train.coevolve_plot import check_same_kind, plot_coevolution
    from swarm_evolve.train.plot import plot_runs

    coevolution = [is_coevolution(run) for run in runs]
    check_same_kind(runs, coevolution)
    if all(coevolution):
        return plot_coevolution(runs, out, labels)
    return plot_runs(runs, out, labels, x=x)


COMMANDS = {"train": train_main, "plot": plot_main}


def command_parser() -> Parser:
    """The top level: `train` (the default, so `swarm-evolve MISSION ...` trains) and `plot`."""
    parser = Parser(prog="swarm-evolve", description="Train a mission's policy, or plot runs.",
                                     usage="swarm-evolve [train] MISSION [options] | swarm-evolve plot RUN... --out F")
    add_version(parser)
    commands = parser.add_subparsers(dest="command", metavar="{train,plot}")
    commands.add_parser("train", add_help=False, parents=[build_parser()],
                        help="train a policy (the default command): swarm-evolve train --help")
    commands.add_parser("plot", add_help=False, parents=[plot_parser()],
                        help="draw learning curves of run folders: swarm-evolve plot --help")
    return parser


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv and argv[0] in COMMANDS:
        return COMMANDS[argv[0]](argv[1:])
    if not argv or argv[0] in ("-h", "--help", "--version"):
        command_parser().parse_args(argv or ["--help"])
    return train_main(argv)


if __name__ == "__main__":
    sys.exit(main())

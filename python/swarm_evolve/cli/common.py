"""What every CLI shares: one parser class, and user errors become one line on stderr and exit code 2,
never a traceback; Ctrl-C and SIGTERM end any command with "interrupted"."""

from __future__ import annotations

import argparse
import os
import stat
import sys
from collections.abc import Callable
from typing import TypeVar

USAGE_ERROR = 2
INTERRUPTED = 130  # 128 + SIGINT, what a shell reports for a command ended by Ctrl-C
T = TypeVar("T")


class HelpFormatter(argparse.RawDescriptionHelpFormatter):
    """Keeps the description and epilog as written, marks a required option so, and ends an option's help
    with its default unless the help already names one (`default ...`) or there is none to name (None,
    False, an empty list)."""

    def _get_help_string(self, action):
        text = action.help or ""
        default = action.default
        if action.required and action.option_strings:
            return f"{text} (required)"
        if ("default" in text or default in (None, False, argparse.SUPPRESS) or default == []
                or not action.option_strings):
            return text
        return f"{text} (default %(default)s)"


class Parser(argparse.ArgumentParser):
    """Every command's parser (the benchmarks' scripts too). It refuses abbreviated flags: argparse's
    default would read `--episodes 3` as `--episodes-per-sample 3`, so a mistyped flag silently changes a
    setting instead of failing. Subcommands' parsers are made of this class too (argparse builds them with
    the class of their parent)."""

    def __init__(self, *args, **kwargs):
        kwargs.setdefault("allow_abbrev", False)
        kwargs.setdefault("formatter_class", HelpFormatter)
        super().__init__(*args, **kwargs)


def add_version(parser) -> None:
    """`--version` prints the command, the package version, the distribution that installed it, the name it
    imports as and the commit it was built from."""
    import swarm_evolve
    from swarm_evolve import build_info

    parser.add_argument("--version", action="version", version=f"{parser.prog} {swarm_evolve.__version__} "
                        f"(distribution {DISTRIBUTION}, import package {swarm_evolve.__name__}, "
                        f"built from commit {build_info.COMMIT})")


DISTRIBUTION = "swarm-evolve"  # the name pip knows; the import name is `swarm_evolve` (README: Installing)


def default_workers() -> int:
    """Every command's --workers default: the cores this process may run on."""
    from swarm_evolve.train.config import machine_cores

    return machine_cores()


def workers_help() -> str:
    return f"worker processes, or Ray actors (default: this machine's cores, {default_workers()} here)"


class UserError(Exception):
    """A problem with the command's input that the user can fix."""


def check_input_file(path: str, flag: str) -> None:
    """Refuses an input that is not a regular file before anything opens it: reading a pipe or a device
    blocks until a writer comes, or never ends."""
    try:
        mode = os.stat(path).st_mode
    except OSError as error:
        raise UserError(f"{flag} {path}: {error.strerror}") from None
    if not stat.S_ISREG(mode):
        raise UserError(f"{flag} {path}: not a regular file (a folder, pipe or device); expected a file")


def stop_on_sigterm() -> None:
    """SIGTERM (a scheduler's pre-emption, `kill`) ends a command like Ctrl-C: a pool's `with` block stops
    the workers and frees the shared memory, instead of the process vanishing and leaving both to the
    resource tracker; guarded() then says "interrupted"."""
    import signal

    def interrupt(signum, frame):
        raise KeyboardInterrupt

    signal.signal(signal.SIGTERM, interrupt)


_engine_threads: list = []  # engine calls an interrupt left running (interruptible())


def interruptible(work: Callable[[], T]) -> T:
    """`work()`, run in a thread so that Ctrl-C or SIGTERM ends the command at once. The engine releases the
    GIL for a whole episode but never looks at signals, so on the main thread a signal would wait for the
    episode's end (seconds, or minutes for a long mission). For work that owns no process or shared memory:
    after an interrupt guarded() ends the process without finalizing the interpreter under the thread."""
    import threading

    outcome: dict = {}

    def target() -> None:
        try:
            outcome["value"] = work()
        except BaseException as error:  # handed to the main thread, which raises it
            outcome["error"] = error

    thread = threading.Thread(target=target, name="engine", daemon=True)
    thread.start()
    try:
        while thread.is_alive():
            thread.join(0.05)
    except KeyboardInterrupt:
        _engine_threads.append(thread)
        raise
    if "error" in outcome:
        raise outcome["error"]
    return outcome["value"]


def one_line_warning(message, category, filename, lineno, file=None, line=None) -> None:
    """`warnings.showwarning` for the commands: `warning: MESSAGE` on stderr, without Python's source line."""
    print(f"warning: {message}", file=file or sys.stderr)


def guarded(body: Callable[[], int], on_interrupt: Callable[[], str] | None = None) -> int:
    """Runs a command's body: its user errors exit 2 with one line, Ctrl-C or SIGTERM exit 130 with
    "interrupted" and, when `on_interrupt` gives one, a line saying how to go on; a Python warning (a policy
    trained on another mission) is one `warning:` line."""
    import signal
    import warnings

    from swarm_evolve.errors import MissionError

    # Put back on the way out, for a caller that runs a command's main() in its own process (a test).
    previous = signal.getsignal(signal.SIGTERM), warnings.showwarning
    stop_on_sigterm()
    warnings.showwarning = one_line_warning
    try:
        return body()
    except (MissionError, UserError) as error:
        print(f"error: {error}", file=sys.stderr)
        return USAGE_ERROR
    except KeyboardInterrupt:
        hint = on_interrupt() if on_interrupt else ""
        print(f"interrupted{'; ' + hint if hint else ''}", file=sys.stderr)
        if any(thread.is_alive() for thread in _engine_threads):
            sys.stdout.flush()
            sys.stderr.flush()
            os._exit(INTERRUPTED)
        return INTERRUPTED
    except BrokenPipeError:
        # The reader (e.g. `| head`) went away; say nothing more and exit quietly.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except OSError as error:  # the system refused a file: a full disk, a read-only folder, a name too long
        if error.filename is None:
            raise
        print(f"error: {error.filename}: {error.strerror or error}", file=sys.stderr)
        return USAGE_ERROR
    finally:
        signal.signal(signal.SIGTERM, previous[0])
        warnings.showwarning = previous[1]


def mission_argument(name: str) -> str:
    """The mission file a command's MISSION names: a path, or a packaged mission's name. A name that is
    neither is an error suggesting the closest packaged mission, and where to see them all."""
    import difflib
    from pathlib import Path

    from swarm_evolve.mission.catalog import packaged_missions, resolve_mission

    path = resolve_mission(name)
    if Path(path).exists():
        return path
    given = Path(name)
    names = list(packaged_missions())
    close = difflib.get_close_matches(given.stem if given.suffix in (".xml", ".yaml") else given.name, names, n=1)
    hint = f" (did you mean '{close[0]}'?)" if close else ""
    raise UserError(f"{name}: mission file not found, and no packaged mission has that name{hint}; "
                    f"swarm-run --list-missions lists them")


def npz_format(path) -> str:
    """The `format` an .npz file of this package declares (policy, member file), or "" for anything else."""
    from pathlib import Path

    from swarm_evolve import npz

    try:
        header = npz.headers(Path(path)).get("format")
        if header is None or npz.nbytes(header) > 1024:
            return ""
        return str(npz.read(Path(path), ["format"])["format"])
    except (npz.NpzError, OSError):
        return ""

"""What every CLI shares: user errors become one line on stderr and exit code 2, never a traceback."""

from __future__ import annotations

import os
import stat
import sys
from collections.abc import Callable

USAGE_ERROR = 2


def add_version(parser) -> None:
    """`--version` prints the command, the package version, the distribution that installed it, the name it
    imports as and the commit it was built from."""
    import swarm_evolve
    from swarm_evolve import build_info

    parser.add_argument("--version", action="version", version=f"{parser.prog} {swarm_evolve.__version__} "
                        f"(distribution {DISTRIBUTION}, import package {swarm_evolve.__name__}, "
                        f"built from commit {build_info.COMMIT})")


DISTRIBUTION = "swarm-evolve"  # the name pip knows; the import name is `swarm_evolve` (README: Installing)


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
    """SIGTERM (a scheduler's pre-emption, `kill`) ends a run like Ctrl-C: the pool's `with` block shuts the
    workers down and frees the shared memory, instead of the process vanishing and leaving both to the
    resource tracker; guarded() then says "interrupted"."""
    import signal

    def interrupt(signum, frame):
        raise KeyboardInterrupt

    signal.signal(signal.SIGTERM, interrupt)


def guarded(body: Callable[[], int]) -> int:
    from swarm_evolve.errors import MissionError

    try:
        return body()
    except (MissionError, UserError) as error:
        print(f"error: {error}", file=sys.stderr)
        return USAGE_ERROR
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # The reader (e.g. `| head`) went away; say nothing more and exit quietly.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except OSError as error:  # the system refused a file: a full disk, a read-only folder, a name too long
        if error.filename is None:
            raise
        print(f"error: {error.filename}: {error.strerror or error}", file=sys.stderr)
        return USAGE_ERROR

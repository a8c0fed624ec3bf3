"""How every benchmark script ends on bad input: swarm-run's one-line error and exit status, no traceback."""

from __future__ import annotations

import sys
from typing import Callable

from swarm_evolve.cli.common import UserError, guarded
from swarm_evolve.layout import LayoutError
from swarm_evolve.policy import PolicyError


def run(main: Callable[[], None]) -> None:
    """Runs a script's `main`; a bad mission, policy file or layout prints `error: ...` and exits 2."""

    def body() -> int:
        try:
            main()
        except (PolicyError, LayoutError) as error:
            raise UserError(str(error)) from None
        return 0

    sys.exit(guarded(body))

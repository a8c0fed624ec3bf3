"""`swarm-evolve`: train a mission's policy with ES, CEM or GASS (arrives with the training issue)."""

from __future__ import annotations

import sys

USAGE = """usage: swarm-evolve MISSION --algo es|cem|gass --iterations K --population N --sigma S --lr A
                    --workers W --out runs/NAME [--resume] [-O key.path=value ...]

Training is not available yet: it needs the neural policy of the combat issue.
The optimizers themselves are usable from Python: swarm.optim.ES, CEM, GASS."""


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    print(USAGE, file=sys.stdout if argv in ([], ["-h"], ["--help"]) else sys.stderr)
    return 0 if argv in (["-h"], ["--help"]) else 2


if __name__ == "__main__":
    sys.exit(main())

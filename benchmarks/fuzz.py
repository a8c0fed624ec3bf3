"""Long fuzz runs of the hostile-input classes of issue #18 (the tests run 500 fixed-seed mission cases).

    .venv/bin/python benchmarks/fuzz.py --cases N [--seed S] [--kind mission|policy|replay] [--keep DIR]

Each case runs in a forked child under a time and memory limit (tests/fuzzing.py) and must end in a clean
run or one error line naming the file. Prints the outcome counts, the slowest case, and every failure;
exits 1 if there was one.
"""

from __future__ import annotations

import sys
import tempfile
import time
from collections import Counter
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from tests import fuzzing  # noqa: E402
from swarm_evolve.cli.common import Parser  # noqa: E402


def main() -> int:
    parser = Parser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=2000)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--kind", choices=sorted(fuzzing.KINDS), default="mission")
    parser.add_argument("--keep", help="write the failing cases into this folder")
    args = parser.parse_args()
    fuzzing.warm()
    mutants, check = fuzzing.KINDS[args.kind]
    outcomes, failures, slowest = Counter(), [], (0.0, "")
    with tempfile.TemporaryDirectory() as tmp:
        for mutant in mutants(args.seed, args.cases):
            path = Path(tmp) / mutant.name
            path.write_bytes(mutant.data)
            started = time.perf_counter()
            outcome, text = fuzzing.run_sandboxed(lambda: check(path))
            slowest = max(slowest, (time.perf_counter() - started, mutant.name))
            problem = fuzzing.check_error_line(text, str(path)) if outcome == "error" else None
            outcomes[outcome] += 1
            if outcome == "crash" or problem:
                failures.append(f"{mutant.name} ({mutant.how}): {problem or ''} {text.strip()[-500:]}")
                if args.keep:
                    Path(args.keep).mkdir(parents=True, exist_ok=True)
                    (Path(args.keep) / mutant.name).write_bytes(mutant.data)
    print(f"{args.kind}: {args.cases} cases, seed {args.seed}: {dict(outcomes)}; "
          f"slowest {slowest[0]:.2f} s ({slowest[1]})")
    for failure in failures:
        print(failure)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

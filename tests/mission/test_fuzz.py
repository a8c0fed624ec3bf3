"""Mutated shipped missions (issue #18): each of 500 fixed-seed cases ends, within a time and memory
limit, in a clean run or one error line naming the file, and the line where the mutant has one.
Longer runs: benchmarks/fuzz.py --cases N."""

import re
from collections import Counter

from tests.fuzzing import check_error_line, load_and_run, mission_mutants, run_sandboxed, special_files, warm

SEED = 18
CASES = 500


def test_mission_mutants_end_in_a_clean_run_or_one_error_line(tmp_path):
    warm()
    failures, outcomes = [], Counter()
    for mutant in mission_mutants(SEED, CASES):
        path = tmp_path / mutant.name
        path.write_bytes(mutant.data)
        outcome, text = run_sandboxed(lambda: load_and_run(path, steps=5))
        problem = check_error_line(text, str(path)) if outcome == "error" else None
        if outcome == "crash" or problem:
            failures.append(f"{mutant.name} ({mutant.how}): {problem or ''} {text.strip()[-300:]}")
        if outcome == "error" and re.match(re.escape(str(path)) + r":\d+: ", text):
            outcome = "error with a line"
        outcomes[outcome] += 1
    assert not failures, f"{len(failures)} of {CASES} cases failed:\n" + "\n".join(failures[:20])
    # Both ends are reached, or the mutants test nothing; most errors can and do name their line.
    assert outcomes["ok"] > 10 and outcomes["error with a line"] > 2 * outcomes["error"], outcomes


def test_mission_inputs_that_are_no_regular_file_give_one_error_line(tmp_path):
    """A pipe, a folder, a device or a name over 255 bytes (issue #33 §5, §6): one line, never a hang."""
    warm()
    for what, path in special_files(tmp_path):
        outcome, text = run_sandboxed(lambda: load_and_run(path))
        assert outcome == "error" and check_error_line(text, str(path)) is None, f"{what}: {outcome} {text}"

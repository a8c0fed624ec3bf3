"""Mutated policy files and replays (issue #18): each fixed-seed case ends, within a time and memory limit,
in a clean load or one error line naming the file; declared sizes are checked before any data is read."""

from collections import Counter

import pytest

from tests.fuzzing import KINDS, check_error_line, run_sandboxed, special_files, warm


@pytest.mark.parametrize("kind", ["policy", "replay"])
def test_mutated_files_load_or_give_one_error_line(kind, tmp_path):
    warm()
    mutants, load = KINDS[kind]
    failures, outcomes = [], Counter()
    for mutant in mutants(18, 150):
        path = tmp_path / mutant.name
        path.write_bytes(mutant.data)
        outcome, text = run_sandboxed(lambda: load(path), timeout_s=10)
        outcomes[outcome] += 1
        problem = check_error_line(text, str(path)) if outcome == "error" else None
        if outcome == "crash" or problem:
            failures.append(f"{mutant.name} ({mutant.how}): {problem or ''} {text.strip()[-300:]}")
    assert not failures, "\n".join(failures[:20])
    assert outcomes["error"] > 50, outcomes


@pytest.mark.parametrize("kind", ["policy", "replay"])
def test_inputs_that_are_no_regular_file_give_one_error_line(kind, tmp_path):
    """A pipe, a folder, a device or a name over 255 bytes (issue #33 §5, §6): one line, never a hang."""
    warm()
    _, load = KINDS[kind]
    for what, path in special_files(tmp_path):
        outcome, text = run_sandboxed(lambda: load(path), timeout_s=10)
        assert outcome == "error" and check_error_line(text, str(path)) is None, f"{what}: {outcome} {text}"

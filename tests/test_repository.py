"""The repository stays small: study runs keep their results, not their training state (docs/results.md).

Checked on the files git tracks, so it runs in a git checkout and skips outside one (an unpacked sdist)."""

import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
LIMIT = 1_000_000  # bytes; a tracked file above it belongs under one of ALLOWED
ALLOWED = ("policies/", "docs/images/")  # the shipped policies and the figures the docs show
NEVER = ("checkpoint.npz", "metrics.jsonl")  # a study's resumable state, and the JSON copy of its metrics.csv


def tracked() -> list[str]:
    if shutil.which("git") is None:
        pytest.skip("git is not installed")
    listed = subprocess.run(["git", "-C", str(ROOT), "ls-files", "-z"], capture_output=True)
    if listed.returncode != 0:
        pytest.skip("not a git checkout")
    # A file deleted in the work tree but not yet from the index has nothing to measure.
    return [p for p in listed.stdout.decode().split("\0") if p and (ROOT / p).is_file()]


def test_no_tracked_file_over_a_megabyte_outside_policies_and_images():
    big = [f"{p} ({(ROOT / p).stat().st_size:,} bytes)" for p in tracked()
           if not p.startswith(ALLOWED) and (ROOT / p).stat().st_size > LIMIT]
    assert not big, f"tracked files over {LIMIT:,} bytes outside {', '.join(ALLOWED)}: {', '.join(big)}"


def test_no_study_run_keeps_its_training_state():
    kept = [p for p in tracked() if p.startswith("benchmarks/results/") and Path(p).name in NEVER]
    assert not kept, f"study runs commit what their tables are made from, not {', '.join(NEVER)}: {', '.join(kept)}"


def test_gitignore_keeps_a_rerun_study_from_adding_its_state():
    if shutil.which("git") is None:
        pytest.skip("git is not installed")
    probes = [f"benchmarks/results/small/es-seed0/{name}" for name in (*NEVER, "best.npz")]
    checked = subprocess.run(["git", "-C", str(ROOT), "check-ignore", "--no-index", *probes],
                             capture_output=True, text=True)
    if checked.returncode == 128:
        pytest.skip("not a git checkout")
    assert checked.stdout.split() == probes

"""A study's run folders as the repository keeps them (docs/results.md): without checkpoint.npz,
metrics.jsonl and best.npz the study's command re-tabulates them to the same table; without the final
mean too it trains the run again from scratch, to the same table."""

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
TINY = ("--arms", "es", "--population", "4", "--iterations", "2", "--seeds", "1", "--test-every", "1",
        "--test-episodes", "2", "--final-episodes", "2", "--workers", "1")


def study(out: Path, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(ROOT / "benchmarks" / "learning.py"), "small", *TINY, *args,
                           "--out", str(out)], cwd=ROOT, capture_output=True, text=True, timeout=600)


def test_a_kept_run_is_re_tabulated_and_one_without_its_final_mean_is_run_again(tmp_path):
    assert study(tmp_path).returncode == 0
    table = (tmp_path / "small" / "table.md").read_text()
    run = tmp_path / "small" / "es-seed0"
    metrics = (run / "metrics.csv").read_bytes()
    for name in ("checkpoint.npz", "metrics.jsonl", "best.npz"):  # what the repository does not keep
        (run / name).unlink()

    again = study(tmp_path)
    assert again.returncode == 0, again.stderr
    assert (tmp_path / "small" / "table.md").read_text() == table
    assert (run / "metrics.csv").read_bytes() == metrics  # read, not trained: no row rewritten
    assert not (run / "checkpoint.npz").exists()

    (run / "latest.npz").unlink()
    rerun = study(tmp_path)
    assert rerun.returncode == 0, rerun.stderr
    assert (run / "checkpoint.npz").exists()  # trained again, from iteration 0
    assert (tmp_path / "small" / "table.md").read_text() == table


def test_a_held_out_table_of_a_run_that_went_further_is_refused(tmp_path):
    assert study(tmp_path).returncode == 0
    shorter = study(tmp_path, "--iterations", "1")
    assert shorter.returncode == 2
    run = tmp_path / "small" / "es-seed0"
    assert shorter.stderr.strip().splitlines() == [
        f"error: {run} holds 2 iterations, so its latest.npz is the mean after 2, not after the 1 asked for; "
        f"ask for --iterations 2, or use another --out"]

"""benchmarks/episode_bits.py: a build compared with its own saved hashes keeps every bit; a saved hash
that differs is named and fails the run; a file that is not a --save is refused in one line."""

import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "benchmarks" / "episode_bits.py"


def bits(*args, cwd):
    return subprocess.run([sys.executable, str(SCRIPT), *args], cwd=cwd, capture_output=True, text=True)


def test_save_then_compare_keeps_every_bit_and_names_a_difference(tmp_path):
    saved = tmp_path / "bits.json"
    # From another folder: the mission is kept relative to the repository, so the file compares anywhere.
    done = bits("--save", str(saved), "--seeds", "2", str(ROOT / "missions" / "base_attack_simple.xml"), cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    record = json.loads(saved.read_text())
    assert record["runs"] == {"missions/base_attack_simple.xml": [0, 1]}
    episodes = [key for key in record["hashes"] if key.startswith("missions/")]
    assert episodes == ["missions/base_attack_simple.xml seed 0", "missions/base_attack_simple.xml seed 1"]
    assert record["hashes"][episodes[0]] != record["hashes"][episodes[1]]  # the seed reaches the hash

    same = bits("--compare", str(saved), cwd=ROOT)
    assert same.returncode == 0, same.stdout + same.stderr
    assert f"{len(record['hashes'])} of {len(record['hashes'])} keep their bits" in same.stdout

    record["hashes"][episodes[1]] = "0" * 64
    saved.write_text(json.dumps(record))
    moved = bits("--compare", str(saved), cwd=ROOT)
    assert moved.returncode == 1
    assert f"differs: {episodes[1]}" in moved.stdout and "differs: lane" not in moved.stdout


def test_a_file_that_is_not_a_save_is_refused_in_one_line(tmp_path):
    wrong = tmp_path / "wrong.json"
    wrong.write_text(json.dumps({"hashes": {}}))
    done = bits("--compare", str(wrong), cwd=tmp_path)
    assert done.returncode == 2
    assert done.stderr.strip().splitlines() == [
        f"error: --compare {wrong}: expected the keys 'build_isa', 'runs' and 'hashes' that --save writes"]
    wrong.write_text(json.dumps({"build_isa": "avx2+fma", "runs": {"missions/base_attack.xml": "0"}, "hashes": {}}))
    done = bits("--compare", str(wrong), cwd=tmp_path)
    assert done.returncode == 2 and done.stderr.strip().splitlines() == [
        f"error: --compare {wrong}: runs.missions/base_attack.xml: expected a list of seeds (integers >= 0), got '0'"]
    for flags in (["--save", "x.json", "--seeds", "0"], ["--compare", str(wrong), "--seeds", "2"]):
        done = bits(*flags, cwd=tmp_path)
        assert done.returncode == 2 and "Traceback" not in done.stderr and "--seeds" in done.stderr
    missing = bits("--compare", str(tmp_path / "absent.json"), cwd=tmp_path)
    assert missing.returncode == 2 and "Traceback" not in missing.stderr and "absent.json" in missing.stderr

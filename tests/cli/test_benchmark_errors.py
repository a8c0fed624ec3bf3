"""The benchmark scripts meet bad input as the commands do: one line naming the file, exit 2, no traceback."""

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BENCHMARKS = ROOT / "benchmarks"
MISSION_SCRIPTS = ("episode", "evolve", "gains", "ray_vs_local", "roofline", "shipped_policy", "bf16_accuracy",
                   "int8_accuracy")


def bench(script, *args, cwd):
    return subprocess.run([sys.executable, str(BENCHMARKS / f"{script}.py"), *args], cwd=cwd,
                          capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize("script", MISSION_SCRIPTS)
def test_a_missing_mission_is_one_located_line(script, tmp_path):
    policy = ("--policy", str(ROOT / "policies" / "base_attack.npz")) if script == "shipped_policy" else ()
    out = bench(script, "--mission", "absent.xml", *policy, cwd=tmp_path)
    assert out.returncode == 2, out.stderr
    assert out.stderr.strip().splitlines() == ["error: absent.xml: mission file not found"]


def test_env_steps_names_its_missing_mission(tmp_path):
    out = bench("env_steps", "--missions", "absent.yaml", cwd=tmp_path)
    assert out.returncode == 2, out.stderr
    assert out.stderr.strip().splitlines() == ["error: absent.yaml: mission file not found"]


def test_a_missing_policy_file_is_one_located_line(tmp_path):
    out = bench("shipped_policy", "--policy", "absent.npz", cwd=tmp_path)
    assert out.returncode == 2, out.stderr
    assert out.stderr.strip().splitlines() == ["error: policy file absent.npz: no such file"]

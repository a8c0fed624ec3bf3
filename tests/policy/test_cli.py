"""`swarm-run --policy TEAM=path.npz`: exit 0 on a fitting file, exit 2 and one line otherwise."""

import json

import numpy as np
import pytest

from swarm_evolve import policy
from swarm_evolve.cli.run import main
from tests.policy.conftest import NEURAL_SMALL

MISSION = str(NEURAL_SMALL)


@pytest.fixture
def zero_policy(tmp_path):
    return str(policy.save(tmp_path / "zero.npz", np.zeros(71_003, np.float32)))


def run(capsys, *args):
    code = main([MISSION, *args])
    out = capsys.readouterr()
    return code, out.out, out.err


def test_policy_file_runs_a_team(capsys, zero_policy):
    code, out, err = run(capsys, "--json", "--policy", f"blue={zero_policy}")
    assert code == 0, err
    with_file = json.loads(out)["teams"]
    code, out, _ = run(capsys, "--json")
    assert code == 0
    assert json.loads(out)["teams"] != with_file  # the file, not the seeded initial policy, flew


def test_repeatable_for_policy_names(capsys, zero_policy):
    code, _, err = run(capsys, "--policy", f"shared={zero_policy}", "--seed", "3")
    assert code == 0, err


@pytest.mark.parametrize("make_arg, message", [
    (lambda d, z: f"blue={d}/missing.npz", "missing.npz: no such file"),
    (lambda d, z: f"green={z}", "no policy or neural team 'green'"),
    (lambda d, z: f"blue{z}", "--policy needs TEAM=POLICY.npz"),
    (lambda d, z: f"blue={d}/damaged.npz", "damaged.npz: cannot read"),
    (lambda d, z: f"blue={d}/small.npz", "has layers 102-8-3 tanh but mission policy 'shared' needs 102-200-200-50-3"),
])
def test_bad_policy_is_a_usage_error(capsys, tmp_path, zero_policy, make_arg, message):
    (tmp_path / "damaged.npz").write_bytes(b"PK\x03\x04 broken")
    policy.save(tmp_path / "small.npz", np.zeros(policy.n_params([102, 8, 3]), np.float32), [102, 8, 3])
    code, out, err = run(capsys, "--policy", make_arg(tmp_path, zero_policy))
    assert code == 2
    assert message in err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err


def test_same_team_twice(capsys, zero_policy):
    code, _, err = run(capsys, "--policy", f"blue={zero_policy}", "--policy", f"blue={zero_policy}")
    assert code == 2 and "given twice" in err


def test_console_script_exit_codes(tmp_path, zero_policy):
    import shutil
    import subprocess
    import sys
    from pathlib import Path

    exe = shutil.which("swarm-run") or str(Path(sys.executable).with_name("swarm-run"))
    ok = subprocess.run([exe, MISSION, "--policy", f"red={zero_policy}"], capture_output=True, text=True, timeout=120)
    assert ok.returncode == 0, ok.stderr
    bad = subprocess.run([exe, MISSION, "--policy", f"red={tmp_path}/nope.npz"], capture_output=True, text=True,
                         timeout=120)
    assert bad.returncode == 2 and bad.stderr.startswith("error: policy file")

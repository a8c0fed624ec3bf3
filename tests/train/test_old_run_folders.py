"""Run folders written by the trainer before its solo and co-evolution loops became one loop over sides
(tests/train/fixtures, made by that code) resume to the same bits that code gave."""

import hashlib
import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from swarm_evolve import _core
from swarm_evolve import policy as policy_files
from swarm_evolve.train import TIMING_COLUMNS, TrainConfig, Trainer
from swarm_evolve.train.coevolve import CoevolveConfig, Coevolver
from swarm_evolve.train.opponent_pool import PoolConfig

# The fixtures' bits are an avx2+fma build's (the machine that made them): FMA contraction and packet width
# move the last bits elsewhere (see the golden score, tests/engine/test_determinism.py).
pytestmark = pytest.mark.skipif(_core.BUILD_ISA != "avx2+fma",
                                reason=f"the fixtures were made by an avx2+fma build, this is {_core.BUILD_ISA}")

HERE = Path(__file__).parent
FIXTURES = HERE / "fixtures"
EXPECTED = json.loads((FIXTURES / "resumed_to_5.json").read_text())
SETTINGS = dict(algo="es", iterations=5, population=4, sigma=0.1, lr=0.05, workers=1, test_every=2, test_episodes=2)


def digest(out: Path, subfolders=("",)) -> dict:
    """What resumed_to_5.json records: untimed rows, the policies' parameter hashes, the checkpoint's."""
    record = {}
    for sub in subfolders:
        folder = out / sub if sub else out
        rows = [json.loads(line) for line in (folder / "metrics.jsonl").read_text().splitlines()]
        record[f"{sub}rows"] = [{k: v for k, v in r.items() if k not in TIMING_COLUMNS} for r in rows]
        for name in ("best.npz", "latest.npz"):
            record[f"{sub}{name}"] = hashlib.sha256(policy_files.load(folder / name).params.tobytes()).hexdigest()
    with np.load(out / "checkpoint.npz") as state:
        record["checkpoint"] = {k: hashlib.sha256(np.ascontiguousarray(state[k]).tobytes()).hexdigest()
                                for k in sorted(state.files) if k != "wall_time"}
    return record


@pytest.fixture
def copied(tmp_path):
    def copy(name: str) -> Path:
        out = tmp_path / name
        shutil.copytree(FIXTURES / name, out)
        return out
    return copy


def test_an_old_solo_run_folder_resumes_bit_for_bit(copied):
    out = copied("solo")
    rows = Trainer(TrainConfig(mission=str(HERE / "missions" / "train_small.yaml"), out=str(out), seed=7, **SETTINGS),
                   resume=True, progress=False).run()
    assert [r["iteration"] for r in rows] == [4, 5]
    assert digest(out) == EXPECTED["solo"]


def test_an_old_coevolution_run_folder_resumes_bit_for_bit(copied):
    out = copied("coevolve")
    train = TrainConfig(mission=str(HERE.parent / "evaluate" / "missions" / "two_policies.yaml"), out=str(out),
                        seed=9, **SETTINGS)
    rows = Coevolver(CoevolveConfig(train, PoolConfig(prob=0.5, every=1, size=2, sampling="recent")), resume=True,
                     progress=False).run()
    assert [r["iteration"] for r in rows["blue"]] == [4, 5]
    assert digest(out, ("blue/", "red/")) == EXPECTED["coevolve"]

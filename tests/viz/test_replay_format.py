"""The replay format has one definition (swarm_evolve.replay_format) that the writer, the reader, the
synthetic replay and docs/replay.md follow."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from swarm_evolve.replay_format import FILE_DTYPES, FORMAT_VERSION, OPTIONAL, SCHEMA, typed
from swarm_evolve.sim import Simulator
from swarm_evolve.viz import make_synthetic_replay, validate_replay
from tests.conftest import MISSIONS

DOC = Path(__file__).resolve().parents[2] / "docs" / "replay.md"


@pytest.fixture(scope="module")
def written():
    return Simulator(MISSIONS / "free_for_all.yaml").run(seed=1, record=True).replay


@pytest.mark.parametrize("make", ["engine", "synthetic"])
def test_the_writers_write_every_key_in_the_formats_dtype(make, written):
    replay = written if make == "engine" else make_synthetic_replay()
    assert set(SCHEMA) <= set(replay) <= set(SCHEMA) | set(OPTIONAL)
    for key, (dtype_class, _) in {**SCHEMA, **OPTIONAL}.items():
        if key in replay:
            assert replay[key].dtype.type is FILE_DTYPES[dtype_class][0], key
    assert replay["format_version"] == FORMAT_VERSION
    validate_replay(replay)


def test_the_engine_writes_the_events_and_the_optional_keys(written):
    # The mission has kills, collisions, shots and base hits, so every event family is written non-empty.
    for key in ("shot_t", "kill_t", "collision_t", "base_hit_t"):
        assert written[key].size > 0, key
    assert set(OPTIONAL) <= set(written)


def test_a_writer_cannot_drift_from_the_format(written):
    with pytest.raises(ValueError, match=r"replay keys \['extra'\] are not in the replay format"):
        typed({**written, "extra": np.zeros(1)})
    partial = dict(written)
    del partial["kill_t"]
    with pytest.raises(ValueError, match=r"replay keys \['kill_t'\] are missing"):
        typed(partial)


def test_the_documented_table_names_every_key():
    text = DOC.read_text(encoding="utf-8")
    table = text[text.index("## File format"):]
    documented = set(re.findall(r"`(\w+)`", "\n".join(line.split("|")[1] for line in table.splitlines()
                                                         if line.startswith("| `"))))
    assert documented == set(SCHEMA) | set(OPTIONAL)
    assert f"## File format (format_version {FORMAT_VERSION})" in text

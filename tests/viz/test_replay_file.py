"""Loading and validating replay files: good files load, every kind of bad file names the file and the key."""

from __future__ import annotations

import numpy as np
import pytest

from swarm_evolve.viz import ReplayError, load_replay, make_synthetic_replay, validate_replay
from swarm_evolve.viz.replay import SCHEMA


def test_synthetic_replay_round_trips_through_a_file(replay, replay_path):
    loaded = load_replay(replay_path)
    assert set(SCHEMA) <= set(loaded)
    np.testing.assert_array_equal(loaded["pos"], replay["pos"])
    np.testing.assert_array_equal(loaded["alive"], replay["alive"])
    assert loaded["mission"] == "synthetic" and loaded["format_version"] == 1
    assert isinstance(loaded["dt"], float)
    # The synthetic replay is useful to renderers only if things happen in it.
    assert loaded["alive"][-1].sum() < loaded["alive"][0].sum()
    assert loaded["shot_hit"].any() and not loaded["shot_hit"].all()
    assert len(loaded["kill_t"]) == 2


@pytest.mark.parametrize("T, N", [(1, 2), (3, 5), (200, 40)])
def test_synthetic_replay_is_valid_at_other_sizes(T, N):
    data = validate_replay(make_synthetic_replay(T=T, N=N, seed=3))
    assert data["pos"].shape == (T, N, 3)


def test_extra_keys_are_ignored(replay):
    assert "future_field" not in validate_replay({**replay, "future_field": np.zeros(3)})


def test_random_bytes_are_a_replay_error_naming_the_file(tmp_path):
    path = tmp_path / "noise.npz"
    path.write_bytes(np.random.default_rng(1).bytes(5000))
    with pytest.raises(ReplayError, match="noise.npz"):
        load_replay(path)


def test_truncated_file_is_a_replay_error_naming_the_file(replay_path):
    data = replay_path.read_bytes()
    replay_path.write_bytes(data[: len(data) // 2])
    with pytest.raises(ReplayError, match=replay_path.name):
        load_replay(replay_path)


def test_corrupted_member_is_a_replay_error_naming_the_file(replay_path):
    # Damage the middle of the archive (member data, not the directory at its end), which only fails
    # when that member is decompressed.
    data = bytearray(replay_path.read_bytes())
    middle = len(data) // 3
    data[middle:middle + 64] = bytes(64)
    replay_path.write_bytes(bytes(data))
    with pytest.raises(ReplayError, match=replay_path.name):
        load_replay(replay_path)


def test_single_array_npy_is_not_a_replay(tmp_path):
    path = tmp_path / "array.npy"
    np.save(path, np.zeros(3))
    with pytest.raises(ReplayError, match="array.npy.*single array"):
        load_replay(path)


def test_missing_file_is_a_replay_error(tmp_path):
    with pytest.raises(ReplayError, match="absent.npz: no such replay file"):
        load_replay(tmp_path / "absent.npz")


@pytest.mark.parametrize("key", sorted(SCHEMA))
def test_each_missing_key_is_named(replay, key):
    del replay[key]
    with pytest.raises(ReplayError, match=f"missing key.*'{key}'"):
        validate_replay(replay, source="r.npz")


def test_missing_key_in_a_file_names_file_and_key(replay, write_replay):
    del replay["alive"]
    with pytest.raises(ReplayError, match=r"r\.npz: missing key\(s\) 'alive'"):
        load_replay(write_replay(replay, "r.npz"))


def test_wrong_shape_names_key_and_expected_shape(replay, write_replay):
    replay["pos"] = replay["pos"][:, :, :2]
    path = write_replay(replay, "bad.npz")
    with pytest.raises(ReplayError) as info:
        load_replay(path)
    message = str(info.value)
    assert "bad.npz" in message and "'pos'" in message
    assert "(50, 6, 2)" in message and "(T, N, 3)" in message


def test_inconsistent_dimension_says_where_it_came_from(replay):
    replay["alive"] = np.ones((50, 7), dtype=bool)
    with pytest.raises(ReplayError, match=r"'alive'.*\(50, 7\).*N=6 from 'pos'"):
        validate_replay(replay)


def test_event_arrays_of_one_family_must_agree_in_length(replay):
    replay["shot_hit"] = replay["shot_hit"][:-1]
    with pytest.raises(ReplayError, match="'shot_hit'"):
        validate_replay(replay)


@pytest.mark.parametrize("key, value, expected", [
    ("pos", lambda r: r["pos"].astype(np.int64), "float64"),
    ("alive", lambda r: r["alive"].astype(np.int8), "bool"),
    ("team", lambda r: np.arange(len(r["team"])), "unicode string"),
    ("team_colour", lambda r: r["team_colour"].astype(np.float64), "uint8"),
    ("shot_shooter", lambda r: r["shot_shooter"].astype(np.float64), "int32"),
])
def test_wrong_dtype_names_key_and_expected_dtype(replay, key, value, expected):
    replay[key] = value(replay)
    with pytest.raises(ReplayError, match=f"'{key}' has dtype .*expected {expected}"):
        validate_replay(replay)


def test_empty_event_arrays_of_any_dtype_are_accepted(replay):
    replay["collision_kind"] = np.zeros(0)  # np.array([]) is float64
    assert validate_replay(replay)["collision_kind"].dtype.kind == "U"


def test_empty_replay_is_rejected(replay):
    for key in ("t", "pos", "vel", "att", "alive"):
        replay[key] = replay[key][:0]
    with pytest.raises(ReplayError, match="T >= 1"):
        validate_replay(replay)


def one_collision(b: int, kind: str) -> dict:
    return {"collision_t": np.array([1.0]), "collision_a": np.array([0], np.int32),
            "collision_b": np.array([b], np.int32), "collision_kind": np.array([kind])}


@pytest.mark.parametrize("change, match", [
    ({"format_version": np.array(2, dtype=np.int32)}, "'format_version' is 2, expected 1"),
    ({"dt": np.array(0.0)}, "'dt'"),
    ({"t": np.linspace(5.0, 0.0, 50)}, "non-decreasing"),
    ({"team": np.array(["green", "blue", "blue", "red", "red", "red"])}, r"\['green'\].*\['blue', 'red'\]"),
    ({"shot_target": np.array([99, 3, 4, 4], np.int32)}, r"'shot_target'.*\[0, 5\]"),
    (one_collision(-2, "ground"), "'collision_b'"),
    (one_collision(-1, "splash"), "splash"),
])
def test_bad_values_are_named(replay, change, match):
    replay.update(change)
    with pytest.raises(ReplayError, match=match):
        validate_replay(replay)


def test_ground_collision_is_valid(replay):
    replay.update(one_collision(-1, "ground"))
    assert validate_replay(replay)["collision_b"].tolist() == [-1]

"""Tacview export: the recording read back by an independent ACMI reader holds every agent's track, the
bases, and every kill, collision and base hit, in Tacview's position and attitude conventions."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

import swarm_evolve
from tests.viz.acmi_reader import read_acmi, read_text
from swarm_evolve.viz import render
from swarm_evolve.viz.tacview import DEFAULT_ORIGIN, EARTH_RADIUS

ORIGIN = (48.5, 7.25)


def with_events(replay: dict) -> dict:
    """The synthetic replay plus a midair collision, a ground collision and a base hit, so every event
    family that destroys or hits something is in the recording."""
    r = dict(replay)
    T = len(r["t"])
    r["alive"] = r["alive"].copy()
    row = int(T * 0.8)
    r["alive"][row:, [0, 1]] = False   # 0 and 1 collide in mid-air
    r["alive"][row + 2:, 2] = False    # 2 hits the ground
    r["collision_t"] = np.array([r["t"][row], r["t"][row + 2]])
    r["collision_a"] = np.array([0, 2], dtype=np.int32)
    r["collision_b"] = np.array([1, -1], dtype=np.int32)
    r["collision_kind"] = np.array(["midair", "ground"])
    r["alive"][5:, 5] = False          # 5 flies into the blue base
    r["base_hit_t"] = np.array([r["t"][5]])
    r["base_hit_agent"] = np.array([5], dtype=np.int32)
    r["base_hit_team"] = np.array([0], dtype=np.int32)
    return r


def haversine(lat1, lon1, lat2, lon2) -> float:
    p1, p2 = math.radians(lat1), math.radians(lat2)
    a = math.sin((p2 - p1) / 2) ** 2 + math.cos(p1) * math.cos(p2) * math.sin(math.radians(lon2 - lon1) / 2) ** 2
    return 2 * EARTH_RADIUS * math.asin(math.sqrt(a))


@pytest.fixture
def recording(replay, tmp_path):
    data = with_events(replay)
    path = render(data, tmp_path / "run.acmi", origin=ORIGIN)
    return data, read_acmi(path)


def agent_objects(rec):
    return {int(o.props["CallSign"].split()[-1]): o for o in rec.objects.values() if o.props["Type"].startswith("Air")}


def test_header_and_reference_point(recording):
    _, rec = recording
    assert float(rec.globals["ReferenceLatitude"]) == ORIGIN[0]
    assert float(rec.globals["ReferenceLongitude"]) == ORIGIN[1]
    assert rec.globals["ReferenceTime"].endswith("Z") and rec.globals["Title"] == "synthetic"
    assert re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ", rec.globals["RecordingTime"])
    assert rec.globals["DataRecorder"] == f"swarm-evolve {swarm_evolve.__version__}"


def test_a_kill_names_the_shooter_as_the_second_object(recording):
    data, rec = recording
    ids = {int(o.props["CallSign"].split()[-1]): o.id for o in agent_objects(rec).values()}
    kills = sorted(ids_ for _, kind, ids_, text in rec.events if kind == "Destroyed" and "shot down" in text)
    expected = sorted([ids[int(v)], ids[int(k)]] for k, v in zip(data["kill_killer"], data["kill_victim"]))
    assert kills == expected and len(kills) > 0


def test_collisions_name_the_other_aircraft_and_a_ground_crash_reads_once(recording):
    data, rec = recording
    ids = {int(o.props["CallSign"].split()[-1]): o.id for o in agent_objects(rec).values()}
    label = {i: f"{data['team'][i]} {i}" for i in ids}
    crashes = {tuple(ids_): text for _, kind, ids_, text in rec.events if kind == "Destroyed" and "shot down" not in text}
    assert crashes[(ids[0], ids[1])] == f"{label[0]}: midair collision with {label[1]}"
    assert crashes[(ids[1], ids[0])] == f"{label[1]}: midair collision with {label[0]}"
    assert crashes[(ids[2],)] == f"{label[2]} crashed into the ground"


def test_every_shot_is_an_event_naming_shooter_and_target(recording):
    data, rec = recording
    ids = {int(o.props["CallSign"].split()[-1]): o.id for o in agent_objects(rec).values()}
    shots = sorted((round(t, 3), ids_[0], ids_[1], text.rsplit(": ", 1)[1]) for t, kind, ids_, text in rec.events
                   if kind == "Message" and " fired at " in text)
    expected = sorted((round(float(t), 3), ids[int(a)], ids[int(b)], "hit" if h else "missed")
                      for t, a, b, h in zip(data["shot_t"], data["shot_shooter"], data["shot_target"], data["shot_hit"]))
    assert shots == expected and len(shots) > 0


def test_allied_teams_share_a_coalition_and_groups_are_entity_groups(replay, tmp_path):
    data = dict(replay)
    data["team_names"] = np.array(["blue", "red"])
    data["team_coalition"] = np.array(["blue+red", "blue+red"])
    data["group"] = np.array([f"wing{i % 2}" for i in range(len(data["team"]))])
    data["group_names"] = np.array(["wing0", "wing1"])
    rec = read_acmi(render(data, tmp_path / "run.acmi"))
    assert {o.props["Coalition"] for o in rec.objects.values()} == {"blue+red"}
    for i, obj in agent_objects(rec).items():
        assert obj.props["Group"] == f"wing{i % 2}"
        assert obj.props["Color"] == {"blue": "Blue", "red": "Red"}[str(data["team"][i])]  # colours stay per team


def test_the_engine_writes_each_teams_coalition():
    from swarm_evolve.replay import coalitions
    from swarm_evolve.sim import Simulator
    from tests.conftest import MISSIONS

    assert coalitions(Simulator(str(MISSIONS / "base_attack_small.yaml")).mission.teams) == ["blue", "red"]
    sim = Simulator(str(MISSIONS / "escorted_strike.yaml"))
    result = sim.run(record=True, seed=1)
    teams = [t.name for t in sim.mission.teams]
    allied = {t.name: set(t.allies) for t in sim.mission.teams}
    coalition = dict(zip(teams, result.replay["team_coalition"].tolist()))
    for team, allies in allied.items():
        assert all(coalition[a] == coalition[team] for a in allies)


def test_every_agent_has_its_whole_track(recording):
    data, rec = recording
    agents = agent_objects(rec)
    assert sorted(agents) == list(range(len(data["team"])))
    gone = {int(v): float(t) for t, v in zip(data["collision_t"], data["collision_a"])}
    gone |= {int(v): float(t) for t, v in zip(data["kill_t"], data["kill_victim"])}
    gone[1] = float(data["collision_t"][0])
    gone[5] = float(data["base_hit_t"][0])
    for i, obj in agents.items():
        rows = [k for k in range(len(data["t"])) if data["alive"][k, i] and data["t"][k] < gone.get(i, math.inf)]
        times = [t for t, _ in obj.track]
        # A frame where nothing changed may be left out; every written frame is a recorded step.
        assert times[0] == pytest.approx(data["t"][rows[0]]) and set(np.round(times, 3)) <= set(np.round(data["t"][rows], 3))
        for t, values in obj.track:
            k = int(round(t / float(data["dt"])))
            x, y, z = data["pos"][k, i]
            u, v = values[6], values[7]
            assert (u, v, values[2]) == pytest.approx((x, y, z), abs=0.006)
            # Lat/lon put the flat world on the sphere: the distance from the origin is the flat one.
            assert haversine(*ORIGIN, values[1], values[0]) == pytest.approx(math.hypot(x, y), rel=1e-4, abs=0.02)
            assert (values[1] - ORIGIN[0]) * y >= 0 and (values[0] - ORIGIN[1]) * x >= 0  # north and east positive
        assert obj.removed_at == (pytest.approx(gone[i]) if i in gone else None)


def test_heading_and_pitch_point_along_the_velocity(recording):
    """Tacview's yaw is clockwise from north and its pitch positive nose up: the nose direction they give,
    in east/north/up, must be the synthetic agents' direction of flight."""
    data, rec = recording
    for i, obj in agent_objects(rec).items():
        for t, values in obj.track:
            k = int(round(t / float(data["dt"])))
            yaw, pitch = math.radians(values[5]), math.radians(values[4])
            nose = np.array([math.sin(yaw) * math.cos(pitch), math.cos(yaw) * math.cos(pitch), math.sin(pitch)])
            vel = data["vel"][k, i] / np.linalg.norm(data["vel"][k, i])
            assert nose @ vel > 0.999
            assert values[8] == values[5]  # Heading: the flat world's north is the sphere's


def test_roll_is_positive_right_wing_down(replay, tmp_path):
    """The replay's roll is -phi (positive = left wing down, cpp/src/engine/vehicle_mesh.h); Tacview's roll is
    positive rolling right. So a replay roll of +0.3 rad is a Tacview roll of -17.2 degrees."""
    data = dict(replay)
    data["att"] = data["att"].copy()
    data["att"][:, 0, 0] = 0.3
    rec = read_acmi(render(data, tmp_path / "roll.acmi"))
    first = next(o for o in rec.objects.values() if o.props.get("CallSign") == "blue 0")
    assert first.track[0][1][3] == pytest.approx(-17.2, abs=0.05)


def test_teams_types_and_bases(recording):
    data, rec = recording
    for i, obj in agent_objects(rec).items():
        team = str(data["team"][i])
        assert obj.props["Coalition"] == team and obj.props["Color"] == {"blue": "Blue", "red": "Red"}[team]
        kind = str(data["kind"][i])
        assert obj.props["Type"] == {"simple_aircraft": "Air+FixedWing", "simple_quadrotor": "Air+Rotorcraft"}[kind]
    bases = [o for o in rec.objects.values() if "Building" in o.props["Type"]]
    assert sorted(b.props["Coalition"] for b in bases) == ["blue", "red"]
    for base in bases:
        m = list(data["team_names"]).index(base.props["Coalition"])
        assert base.track[0][1][3:5] == pytest.approx(list(data["team_base"][m][:2]))
        assert float(base.props["Radius"]) == data["team_base_radius"][m]


def test_every_kill_collision_and_base_hit_is_an_event(recording):
    data, rec = recording
    ids = {int(o.props["CallSign"].split()[-1]): o.id for o in agent_objects(rec).values()}
    destroyed = sorted((round(t, 3), ids_[0]) for t, kind, ids_, _ in rec.events if kind == "Destroyed")
    expected = [(round(float(t), 3), ids[int(v)]) for t, v in zip(data["kill_t"], data["kill_victim"])]
    expected += [(round(float(data["collision_t"][0]), 3), ids[0]), (round(float(data["collision_t"][0]), 3), ids[1]),
                 (round(float(data["collision_t"][1]), 3), ids[2])]
    assert destroyed == sorted(expected)
    for t, kind, ids_, _ in rec.events:  # each destroyed object is removed at its event's time
        if kind == "Destroyed":
            assert rec.objects[ids_[0]].removed_at == pytest.approx(t)
    hits = [(t, ids_, text) for t, kind, ids_, text in rec.events if kind == "Message" and "base" in text]
    assert len(hits) == 1 and hits[0][0] == pytest.approx(data["base_hit_t"][0])
    assert ids[5] in hits[0][1] and "blue base" in hits[0][2]
    assert rec.objects[ids[5]].removed_at == pytest.approx(hits[0][0])


def test_zipped_recording_holds_the_same_text(replay, tmp_path):
    plain = render(replay, tmp_path / "run.acmi")
    zipped = render(replay, tmp_path / "run.zip.acmi")
    assert zipped.read_bytes()[:2] == b"PK"
    def text(path):  # but the export's wall-clock time, which may differ by a second
        return [line for line in read_text(path).splitlines() if not line.startswith("0,RecordingTime=")]

    assert text(zipped) == text(plain)
    assert read_acmi(zipped).globals["ReferenceLatitude"] == f"{DEFAULT_ORIGIN[0]:.7f}"


def test_every_samples_the_tracks(replay, tmp_path):
    rec = read_acmi(render(replay, tmp_path / "run.acmi", every=5))
    times = {round(t, 3) for o in rec.objects.values() for t, _ in o.track}
    assert times <= {round(float(t), 3) for t in replay["t"][::5]}


def test_cli_writes_acmi_and_rejects_a_bad_origin(cli, replay_path, tmp_path):
    result = cli(replay_path, "--out", "run.acmi", "--origin", "10.5,-20")
    assert result.returncode == 0, result.stderr
    assert float(read_acmi(tmp_path / "run.acmi").globals["ReferenceLongitude"]) == -20
    for bad in ("north", "91,0", "1,2,3"):
        result = cli(replay_path, "--out", "bad.acmi", "--origin", bad)
        assert result.returncode == 2 and "origin" in result.stderr
        assert len(result.stderr.strip().splitlines()) == 1 and "Traceback" not in result.stderr
        assert not (tmp_path / "bad.acmi").exists()

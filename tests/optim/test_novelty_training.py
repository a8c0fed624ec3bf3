"""`swarm-evolve --algo ns_es / nsr_es` on the tiny training mission: the loop tells them each sample's BC,
the archive grows by one per iteration, a run resumes bit for bit, and Ray repeats the local pool's run."""

import json
from pathlib import Path

import numpy as np
import pytest

from swarm_evolve import policy as policy_files
from swarm_evolve.train import TrainConfig, Trainer, TrainError
from swarm_evolve.train.run_folder import load_checkpoint, save_checkpoint
from tests.train.test_training import MISSION, untimed


def config(out, algo, **changes) -> TrainConfig:
    values = dict(mission=MISSION, out=str(out), algo=algo, iterations=2, population=4, sigma=0.1, lr=0.05,
                  workers=2, seed=3, test_every=1, test_episodes=2, options={"agents": 2})
    values.update(changes)
    return TrainConfig(**values)


@pytest.mark.parametrize("algo", ["ns_es", "nsr_es"])
def test_novelty_search_trains_and_resumes_bit_for_bit(tmp_path, algo):
    whole = Trainer(config(tmp_path / "whole", algo, iterations=3), progress=False).run()
    assert [r["iteration"] for r in whole] == [1, 2, 3] and all(np.isfinite(r["train_median"]) for r in whole)
    state = load_checkpoint(tmp_path / "whole")
    archive = state["opt/archive"]  # the default BC, position: progress, offset, then 3 counts per agent
    assert archive.shape == (3, 5) and np.all(archive[:, 2:] >= 0) and np.all(archive[:, 2:] <= 1)
    assert np.all(np.abs(archive[:, :2]) < 2)  # the final positions lie about the bases, 500 m apart
    assert state["opt/agent_steps"].sum() == 3 and np.all(state["opt/agent_steps"] >= 1)  # both visited
    out = tmp_path / "resumed"
    first = Trainer(config(out, algo, iterations=1), progress=False).run()
    second = Trainer(config(out, algo, iterations=3), resume=True, progress=False).run()
    assert untimed(first + second) == untimed(whole)
    resumed = load_checkpoint(out)
    for key in resumed:
        if key != "wall_time":
            assert np.array_equal(resumed[key], state[key]), key


def test_nsr_es_on_ray_repeats_the_local_pool(ray_cluster, tmp_path):
    local = Trainer(config(tmp_path / "local", "nsr_es", workers=1), progress=False).run()
    on_ray = Trainer(config(tmp_path / "ray", "nsr_es", backend="ray"), progress=False).run()
    assert untimed(on_ray) == untimed(local)


def with_text(tmp_path, old: str, new: str) -> str:
    text = Path(MISSION).read_text()
    assert old in text
    path = tmp_path / "mission.yaml"
    path.write_text(text.replace(old, new, 1))
    return str(path)


NAMED = "optimize:\n  weights:\n  - policy: attack\n  behaviour: outcome\n"


@pytest.mark.parametrize("options, size", [({"agents": 2}, 3), ({"agents": 2, "behaviour": "engagement"}, 7)])
def test_the_mission_names_the_bc_and_option_overrides_it(tmp_path, options, size):
    mission = with_text(tmp_path, "interactions:", NAMED + "interactions:")
    Trainer(config(tmp_path / "run", "nsr_es", mission=mission, iterations=1, options=options), progress=False).run()
    assert load_checkpoint(tmp_path / "run")["opt/archive"].shape == (1, size)  # outcome 3, engagement 7


def test_position_on_a_mission_without_an_enemy_base_is_one_clear_error(tmp_path):
    mission = with_text(tmp_path, "  base: [-300, 0, 0]\n", "  base: [-300, 0, 0]\n  allies: [red]\n")
    with pytest.raises(TrainError) as info:
        Trainer(config(tmp_path / "run", "nsr_es", mission=mission), progress=False)
    assert str(info.value) == (f"{mission}: behaviour 'position' needs an enemy base, and every other team is an ally "
                               "of 'blue', so nsr_es cannot use behaviour 'position' (nsr_es's default); choose "
                               "another with --option behaviour=outcome or the mission's optimize.behaviour")
    Trainer(config(tmp_path / "outcome", "nsr_es", mission=mission, iterations=1,
                   options={"agents": 2, "behaviour": "outcome"}), progress=False).run()  # another BC trains


def test_a_run_whose_archive_holds_another_bc_is_refused_on_resume(tmp_path):
    """A run started when `outcome` was the default holds 3-entry BCs; `position` (now the default) has 5."""
    out = tmp_path / "run"
    Trainer(config(out, "nsr_es", iterations=1, options={"agents": 2}), progress=False).run()
    state = dict(load_checkpoint(out))
    state["opt/archive"], state["opt/agent_bc"] = state["opt/archive"][:, 2:], state["opt/agent_bc"][:, 2:]
    save_checkpoint(out, state)
    with pytest.raises(TrainError, match=r"the checkpoint's archive holds behaviour characterisations of 3 entries, "
                                         r"but behaviour 'position' has 5"):
        Trainer(config(out, "nsr_es", iterations=2, options={"agents": 2}), resume=True, progress=False).run()


@pytest.mark.parametrize("named, options, recorded", [("", {"agents": 2}, "position"),
                                                      (NAMED, {"agents": 2}, "outcome"),
                                                      (NAMED, {"agents": 2, "behaviour": "engagement"}, "engagement")])
def test_the_bc_a_run_uses_is_recorded_in_its_config_and_policy(tmp_path, named, options, recorded):
    """The BC comes from --option, the mission or the default; config.json and the policy file say which, so
    the run folder resumes as the run it was when the default moves."""
    mission = with_text(tmp_path, "interactions:", named + "interactions:")
    out = tmp_path / "run"
    Trainer(config(out, "nsr_es", mission=mission, iterations=1, options=options), progress=False).run()
    assert json.loads((out / "config.json").read_text())["options"]["behaviour"] == recorded
    assert policy_files.load(out / "latest.npz").metadata["settings"]["options"]["behaviour"] == recorded
    Trainer(config(out, "nsr_es", mission=mission, options=options), resume=True, progress=False).run()

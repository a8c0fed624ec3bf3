"""Blockwise training (issue #15): block settings from the optimize section or the config, per-block metrics,
checkpoints and resume over every block, and the member files `swarm-run --policy` loads."""

import json
from pathlib import Path

import numpy as np
import pytest

from swarm_evolve.cli import run as run_cli
from swarm_evolve.layout import mission_layout
from swarm_evolve.layout.files import load_member
from swarm_evolve.optim.blockwise import Blockwise
from swarm_evolve.optim.gass import GASS
from swarm_evolve.policy import PolicyError
from swarm_evolve.sim import Simulator
from swarm_evolve.train import TIMING_COLUMNS, ConfigError, TrainConfig, Trainer
from swarm_evolve.train.config import UNRECORDED_DEFAULTS

TUNED = Path(__file__).parents[1] / "layout" / "missions" / "tuned.yaml"
MIXED_BLOCKS = "  blocks:\n  - name: gains\n    algo: gass\n    sigma: 0.2\n    lr: 0.5\n"


def mixed_mission(tmp_path, blocks=MIXED_BLOCKS) -> str:
    path = tmp_path / "mixed.yaml"
    path.write_text(TUNED.read_text() + blocks)
    return str(path)


def config(mission, out, **changes) -> TrainConfig:
    values = dict(mission=mission, out=str(out), iterations=3, population=6, sigma=0.1, lr=0.05, workers=2, seed=4,
                  test_every=2, test_episodes=2)
    values.update(changes)
    return TrainConfig(**values)


def untimed(rows):
    return [{k: v for k, v in row.items() if k not in TIMING_COLUMNS} for row in rows]


def test_the_sections_blocks_train_each_with_its_own_optimizer_and_resume_bit_for_bit(tmp_path):
    mission = mixed_mission(tmp_path)
    trainer = Trainer(config(mission, tmp_path / "ref"), progress=False)
    assert isinstance(trainer.sides[0].optimizer, Blockwise)
    assert [(n, o.name) for n, o in trainer.sides[0].optimizer.parts] == [("attack@0", "es"), ("attack@1", "es"),
                                                                ("gains", "gass")]
    reference = trainer.run()
    first = Trainer(config(mission, tmp_path / "run", iterations=1), progress=False).run()
    rest = Trainer(config(mission, tmp_path / "run"), resume=True, progress=False).run()
    assert untimed(first + rest) == untimed(reference)
    one_worker = Trainer(config(mission, tmp_path / "one", workers=1), progress=False).run()
    assert untimed(one_worker) == untimed(reference)
    row = reference[-1]
    assert row["gains/sigma_mean"] != 0.2  # GASS adapted the gains' σ ...
    assert row["attack@0/sigma_mean"] == 0.1  # ... while ES kept the run's σ on the weights
    assert row["attack@0/param_norm"] > 0 and row["gains/update_norm"] > 0
    header = (tmp_path / "ref" / "metrics.csv").read_text().splitlines()[0]
    assert "gains/sigma_max" in header and "attack@1/param_norm" in header
    with np.load(tmp_path / "ref" / "checkpoint.npz") as state:
        assert {"opt/gains/sigma", "opt/attack@0/adam_m", "opt/attack@1/mean"} <= set(state.files)


def test_the_config_sets_blocks_and_overrides_the_section(tmp_path):
    mission = mixed_mission(tmp_path)
    trainer = Trainer(config(mission, tmp_path / "run", blocks={"gains": {"lr": 0.25}, "attack": {"algo": "cem"}}),
                      progress=False)
    parts = dict(trainer.sides[0].optimizer.parts)
    assert parts["gains"].name == "gass" and parts["gains"].lr_schedule(0) == 0.25  # section's algo, config's lr
    assert parts["attack@0"].name == "cem" and parts["attack@1"].name == "cem"    # a policy covers its copies
    assert all(o.mirrored for o in parts.values())                                 # the run's (es) mirroring


def test_without_block_settings_the_run_is_one_optimizer(tmp_path):
    trainer = Trainer(config(str(TUNED), tmp_path / "run"), progress=False)
    assert trainer.sides[0].optimizer.name == "es"


@pytest.mark.parametrize("blocks, fragment", [
    ({"gainz": {"algo": "gass"}}, "blocks.gainz: the layout attack@0\\[851\\] \\+ attack@1\\[851\\] \\+ gains\\[2\\] "
                                  "has no such block"),
    ({"gains": {"algo": "sep_cma"}}, "blocks.gains.algo: 'sep_cma' cannot share a population"),
    ({"gains": {"sigma": -1}}, "blocks.gains.sigma: expected a number > 0"),
    ({"gains": {"sgima": 1}}, "blocks.gains.sgima: unknown key"),
    ({"gains": {"algo": "gass", "options": {"elite_frac": 0.1}}}, "blocks.gains: unknown option"),
])
def test_bad_block_settings_are_one_clear_error(tmp_path, blocks, fragment):
    with pytest.raises(ConfigError, match=fragment):
        Trainer(config(str(TUNED), tmp_path / "run", blocks=blocks), progress=False)


def test_swarm_run_loads_a_member_file_and_refuses_one_of_another_layout(tmp_path, capsys):
    mission = mixed_mission(tmp_path)
    Trainer(config(mission, tmp_path / "run", iterations=1, test_every=0), progress=False).run()
    best = tmp_path / "run" / "best.npz"
    sim = Simulator(mission)
    layout = mission_layout(sim)
    vector = load_member(best, layout)
    assert run_cli.main([mission, "--policy", str(best), "--json", "--seed", "3"]) == 0
    shown = json.loads(capsys.readouterr().out)
    from swarm_evolve.cli.run import member_simulator

    member_sim, policies = member_simulator(sim, str(best))
    expected = member_sim.run(seed=3, policies=policies)
    assert shown["teams"]["blue"]["score"] == expected.teams["blue"].score
    assert set(policies) == {"attack@0", "attack@1"} and np.array_equal(policies["attack@0"],
                                                                       vector[:851].astype(np.float32))
    shared = tmp_path / "shared.yaml"
    shared.write_text(Path(mission).read_text().replace("copies: per_group", "copies: shared")
                      .replace(MIXED_BLOCKS, ""))
    with pytest.raises(PolicyError, match=r"holds layout attack@0\[851\] \+ attack@1\[851\] \+ gains\[2\], but "
                                          r"mission tuned trains layout attack\[851\] \+ gains\[2\]"):
        load_member(best, mission_layout(Simulator(str(shared))))
    assert run_cli.main([str(shared), "--policy", str(best)]) == 2
    assert "trains layout attack[851] + gains[2]" in capsys.readouterr().err


def test_a_member_file_starts_a_run(tmp_path):
    mission = mixed_mission(tmp_path)
    Trainer(config(mission, tmp_path / "a", iterations=1, test_every=0), progress=False).run()
    best = tmp_path / "a" / "best.npz"
    trainer = Trainer(config(mission, tmp_path / "b", init=str(best)), progress=False)
    assert np.array_equal(trainer.sides[0].optimizer.mean, load_member(best, trainer.target.layout))


def test_per_agent_copies_train_and_their_best_is_a_member_file_swarm_run_flies(tmp_path, capsys):
    # Weights alone, one block of four networks under the policy's own name: saved as a member file, never as
    # a policy file of one network (which cannot hold four).
    per_agent = tmp_path / "per_agent.yaml"
    per_agent.write_text(TUNED.read_text().split("  gains:")[0].replace("copies: per_group", "copies: per_agent"))
    Trainer(config(str(per_agent), tmp_path / "run", iterations=1, test_every=0), progress=False).run()
    best = tmp_path / "run" / "best.npz"
    layout = mission_layout(Simulator(str(per_agent)))
    assert layout.names == ("attack",) and layout.size == 4 * 851
    assert load_member(best, layout).size == layout.size
    assert run_cli.main([str(per_agent), "--policy", str(best), "--json", "--seed", "3"]) == 0
    assert json.loads(capsys.readouterr().out)["teams"]["blue"]["score"] is not None


def test_a_mission_block_of_another_algorithm_records_its_tuned_options(tmp_path):
    """The section's gains block names GASS without a β: config.json records the β it ran with, so the folder
    resumes as the run it was when GASS's default moves (docs/tuning.md)."""
    mission = mixed_mission(tmp_path)
    out = tmp_path / "run"
    Trainer(config(mission, out, iterations=1), progress=False).run()
    assert json.loads((out / "config.json").read_text())["blocks"] == {"gains": {"options": {"beta": GASS.DEFAULTS["beta"]}}}
    resumed = Trainer(config(mission, out), resume=True, progress=False)
    assert dict(resumed.sides[0].optimizer.parts)["gains"].beta == GASS.DEFAULTS["beta"]
    given = Trainer(config(mission, tmp_path / "given", blocks={"gains": {"options": {"beta": 3.0}}}), progress=False)
    assert dict(given.sides[0].optimizer.parts)["gains"].beta == 3.0


def test_a_folder_from_before_block_options_were_recorded_resumes_with_the_values_of_then(tmp_path):
    mission = mixed_mission(tmp_path)
    out = tmp_path / "run"
    Trainer(config(mission, out, iterations=1), progress=False).run()
    path = out / "config.json"
    stored = json.loads(path.read_text())
    del stored["blocks"]  # as config.json was written before: the block ran with β 4, GASS's default then
    path.write_text(json.dumps(stored))
    resumed = Trainer(config(mission, out), resume=True, progress=False)
    assert dict(resumed.sides[0].optimizer.parts)["gains"].beta == UNRECORDED_DEFAULTS["gass"]["beta"] == 4.0

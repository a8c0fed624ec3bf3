"""Each algorithm's own σ and lr defaults (issue #17 §1): filled into the config, recorded in the run and
shown by --help, since one lr cannot mean Adam's step, CEM's smoothing and GASS's natural-gradient step."""

import json

import pytest

from swarm_evolve.cli.evolve import build_parser, main
from swarm_evolve.optim import OPTIMIZERS
from swarm_evolve.train import TIMING_COLUMNS, TrainConfig, Trainer
from swarm_evolve.train.config import check
from tests.train.test_training import MISSION


@pytest.mark.parametrize("algo", sorted(OPTIMIZERS))
def test_unset_sigma_and_lr_take_the_algorithms_defaults(algo):
    config = check(TrainConfig(mission=MISSION, out="unused", algo=algo))
    assert (config.sigma, config.lr) == (OPTIMIZERS[algo].DEFAULTS["sigma"], OPTIMIZERS[algo].DEFAULTS["lr"])
    given = check(TrainConfig(mission=MISSION, out="unused", algo=algo, sigma=0.3, lr=0.7))
    assert (given.sigma, given.lr) == (0.3, 0.7)


def test_the_algorithms_do_not_share_one_lr():
    assert len({OPTIMIZERS[a].DEFAULTS["lr"] for a in ("es", "cem", "gass")}) > 1


def test_the_run_folder_records_the_values_used(tmp_path):
    out = tmp_path / "run"
    Trainer(TrainConfig(mission=MISSION, out=str(out), algo="cem", iterations=1, population=6, test_every=0),
            progress=False).run()
    stored = json.loads((out / "config.json").read_text())
    assert (stored["sigma"], stored["lr"]) == (OPTIMIZERS["cem"].DEFAULTS["sigma"], OPTIMIZERS["cem"].DEFAULTS["lr"])


def test_help_shows_every_algorithms_defaults():
    text = " ".join(build_parser().format_help().split())
    for name, cls in OPTIMIZERS.items():
        assert f"{name} {cls.DEFAULTS['lr']:g}" in text and f"{name} {cls.DEFAULTS['sigma']:g}" in text
    assert "elite_frac=" in text and "beta=" in text and "gamma=" in text


def test_a_tuned_option_is_recorded_with_the_run(tmp_path):
    """CEM's elite fraction came from a grid (issue #31) and may move again: config.json holds the value."""
    out = tmp_path / "run"
    Trainer(TrainConfig(mission=MISSION, out=str(out), algo="cem", iterations=1, population=6, test_every=0),
            progress=False).run()
    stored = json.loads((out / "config.json").read_text())
    assert stored["options"] == {"elite_frac": OPTIMIZERS["cem"].DEFAULTS["elite_frac"]}
    given = check(TrainConfig(mission=MISSION, out="unused", algo="cem", options={"elite_frac": 0.3}))
    assert given.options == {"elite_frac": 0.3}


def test_a_run_folder_from_before_options_were_recorded_resumes_with_the_value_it_used(tmp_path):
    """A CEM config.json without elite_frac was written when the default was 0.2: resuming it continues the
    run it was (the same rows as an uninterrupted run at 0.2), not one at today's default."""
    settings = dict(mission=MISSION, algo="cem", population=6, test_every=1, test_episodes=2, workers=1)
    whole = tmp_path / "whole"
    Trainer(TrainConfig(out=str(whole), iterations=2, options={"elite_frac": 0.2}, **settings), progress=False).run()
    old = tmp_path / "old"
    Trainer(TrainConfig(out=str(old), iterations=1, options={"elite_frac": 0.2}, **settings), progress=False).run()
    config = json.loads((old / "config.json").read_text())
    config["options"] = {}  # as the trainer wrote it before
    (old / "config.json").write_text(json.dumps(config, indent=2))
    assert main(["--resume", "--out", str(old), "--iterations", "2", "--quiet"]) == 0

    def rows(folder):
        return [{k: v for k, v in r.items() if k not in TIMING_COLUMNS}
                for r in map(json.loads, (folder / "metrics.jsonl").read_text().splitlines())]
    assert rows(old) == rows(whole)
    assert OPTIMIZERS["cem"].DEFAULTS["elite_frac"] != 0.2  # else this test would not tell the two apart

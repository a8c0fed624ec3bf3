"""Each algorithm's own σ and lr defaults (issue #17 §1): filled into the config, recorded in the run and
shown by --help, since one lr cannot mean Adam's step, CEM's smoothing and GASS's natural-gradient step."""

import json

import pytest

from swarm_evolve.cli.evolve import build_parser
from swarm_evolve.optim import OPTIMIZERS
from swarm_evolve.train import TrainConfig, Trainer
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

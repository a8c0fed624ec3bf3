"""Training a mission's optimize section: a member of two network copies and gains, resumed bit for bit."""

from pathlib import Path

import numpy as np
import pytest

from swarm_evolve.train import TIMING_COLUMNS, TrainConfig, Trainer
from swarm_evolve.train.loop import TrainError

TUNED = str(Path(__file__).parents[1] / "layout" / "missions" / "tuned.yaml")


def config(out, **changes) -> TrainConfig:
    values = dict(mission=TUNED, out=str(out), iterations=3, population=6, sigma=0.1, lr=0.05, workers=2, seed=4,
                  test_every=2, test_episodes=2)
    values.update(changes)
    return TrainConfig(**values)


def untimed(rows):
    return [{k: v for k, v in row.items() if k not in TIMING_COLUMNS} for row in rows]


def test_a_layout_trains_and_resumes_bit_for_bit(tmp_path):
    reference = Trainer(config(tmp_path / "ref"), progress=False).run()
    first = Trainer(config(tmp_path / "run", iterations=1), progress=False).run()
    rest = Trainer(config(tmp_path / "run"), resume=True, progress=False).run()
    assert untimed(first + rest) == untimed(reference)
    with np.load(tmp_path / "ref" / "latest.npz") as member:
        assert member["format"] == "swarm-member-1"
        assert member["blocks"].tolist() == ["attack@0", "attack@1", "gains"]
        assert member["sizes"].tolist() == [851, 851, 2]
        gains = member["vector"][-2:]
    assert not np.array_equal(gains, [1.25, 0.5])  # the gains moved from the mission's values


@pytest.mark.parametrize("changes, fragment", [
    ({"policy": "attack"}, "declares what is trained; drop --policy"),
    ({"team": "red"}, "differs from the optimize section's team 'blue'"),
])
def test_settings_that_contradict_the_section_are_refused(tmp_path, changes, fragment):
    with pytest.raises(TrainError, match=fragment):
        Trainer(config(tmp_path / "run", **changes), progress=False)

"""Optional TensorBoard logging (`swarm-evolve --tensorboard`): every metrics column, one step per iteration.

Uses tensorboardX (the `tensorboard` extra), which writes event files without TensorFlow or PyTorch.
The events go to RUN/tensorboard, so `tensorboard --logdir runs` shows every run side by side.
"""

from __future__ import annotations

from pathlib import Path

FOLDER = "tensorboard"


class TensorBoardLog:
    def __init__(self, run_folder: Path):
        try:
            from tensorboardX import SummaryWriter
        except ImportError:
            raise ImportError("--tensorboard needs tensorboardX: pip install 'swarm-evolve[tensorboard]' "
                              "(or pip install tensorboardX)") from None
        self.writer = SummaryWriter(str(Path(run_folder) / FOLDER))

    @staticmethod
    def tag(column: str) -> str:
        """train_median -> train/median, so TensorBoard groups the train and test statistics."""
        for prefix in ("train_", "test_"):
            if column.startswith(prefix):
                return prefix[:-1] + "/" + column[len(prefix):]
        return "run/" + column

    def write(self, row: dict) -> None:
        step = int(row["iteration"])
        for column, value in row.items():
            if column != "iteration" and value is not None:
                self.writer.add_scalar(self.tag(column), float(value), step)
        self.writer.flush()

    def close(self) -> None:
        self.writer.close()

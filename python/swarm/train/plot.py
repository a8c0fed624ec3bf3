"""Learning curves in the style of the paper's Fig. 4: training scores per iteration as a median line with
a 25-75 % band, and test scores of the mean policy, for one or more runs overlaid."""

from __future__ import annotations

from pathlib import Path

from swarm.train import run_folder as rf


class PlotError(ValueError):
    pass


def read_run(folder: Path) -> list[dict]:
    rows = rf.MetricsLog(folder, []).read() if (folder / rf.METRICS_JSONL).exists() else None
    if not rows:
        raise PlotError(f"{folder}: no {rf.METRICS_JSONL} with any iteration (is it a swarm-evolve run folder?)")
    return rows


def plot_runs(folders: list[str | Path], out: str | Path, labels: list[str] | None = None) -> Path:
    import matplotlib

    matplotlib.use("Agg")  # files only; no display needed
    import matplotlib.pyplot as plt

    folders = [Path(f) for f in folders]
    runs = [read_run(f) for f in folders]
    labels = labels or [f.name for f in folders]
    fig, (train_ax, test_ax) = plt.subplots(1, 2, figsize=(11, 4), constrained_layout=True)
    for rows, label in zip(runs, labels):
        it = [r["iteration"] for r in rows]
        line, = train_ax.plot(it, [r["train_median"] for r in rows], label=label)
        train_ax.fill_between(it, [r["train_q25"] for r in rows], [r["train_q75"] for r in rows],
                              color=line.get_color(), alpha=0.25, linewidth=0)
        tested = [r for r in rows if r.get("test_median") is not None]
        if tested:
            ti = [r["iteration"] for r in tested]
            test_ax.plot(ti, [r["test_median"] for r in tested], marker="o", color=line.get_color(), label=label)
            test_ax.fill_between(ti, [r["test_q25"] for r in tested], [r["test_q75"] for r in tested],
                                 color=line.get_color(), alpha=0.25, linewidth=0)
    train_ax.set(title="Training scores (median, 25-75 %)", xlabel="iteration", ylabel="score")
    test_ax.set(title="Test scores of the mean policy", xlabel="iteration", ylabel="score")
    for ax in (train_ax, test_ax):
        ax.grid(alpha=0.3)
        ax.legend()
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=120)
    plt.close(fig)
    return out

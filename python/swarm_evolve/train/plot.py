"""Learning curves in the style of the paper's Fig. 4, for one or more runs overlaid: training scores per
iteration as a median line with its 25-75 % band and the best member as a dotted line, and test scores of
the mean policy as markers with their 25-75 % range (not joined, so iterations without a test show as gaps).

The x axis is episodes by default, so runs with different populations compare at equal cost; `x="iteration"`
plots per iteration. Legend labels come from each run's config.json (algorithm and settings)."""

from __future__ import annotations

import json
from pathlib import Path

from swarm_evolve.train import run_folder as rf

X_AXES = {"episodes": "episodes", "iteration": "iteration"}


class PlotError(ValueError):
    pass


def read_run(folder: Path) -> list[dict]:
    rows = rf.MetricsLog(folder, []).read() if (folder / rf.METRICS_JSONL).exists() else None
    if not rows:
        raise PlotError(f"{folder}: no {rf.METRICS_JSONL} with any iteration (is it a swarm-evolve run folder?)")
    return rows


def run_label(folder: Path) -> str:
    """"es N=300 σ=0.02 lr=0.01" from the run's config.json; the folder name when it has none."""
    try:
        config = json.loads((folder / rf.CONFIG).read_text())
        label = f"{config['algo']} N={config['population']} σ={config['sigma']:g} lr={config['lr']:g}"
    except (OSError, ValueError, KeyError, TypeError):
        return folder.name
    options = config.get("options") or {}
    extra = " ".join(f"{k}={v}" for k, v in sorted(options.items()))
    return f"{label} {extra}".strip() + (f" seed {config['seed']}" if config.get("seed") else "")


def plot_runs(folders: list[str | Path], out: str | Path, labels: list[str] | None = None,
              x: str = "episodes") -> Path:
    import matplotlib

    matplotlib.use("Agg")  # files only; no display needed
    import matplotlib.pyplot as plt

    fig = curves_figure(folders, labels, x)
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=120)
    plt.close(fig)
    return out


def curves_figure(folders: list[str | Path], labels: list[str] | None = None, x: str = "episodes"):
    """The figure plot_runs saves: training axes first, test axes second."""
    import matplotlib.pyplot as plt

    if x not in X_AXES:
        raise PlotError(f"x axis must be one of {', '.join(X_AXES)}, got '{x}'")
    folders = [Path(f) for f in folders]
    runs = [read_run(f) for f in folders]
    labels = labels or [run_label(f) for f in folders]
    fig, (train_ax, test_ax) = plt.subplots(1, 2, figsize=(12, 4.5), constrained_layout=True)
    for rows, label in zip(runs, labels):
        xs = [r[x] for r in rows]
        line, = train_ax.plot(xs, [r["train_median"] for r in rows], label=f"{label}: median", linewidth=1.8)
        colour = line.get_color()
        q25, q75 = [r["train_q25"] for r in rows], [r["train_q75"] for r in rows]
        # A fill alone vanishes when a band is narrow or sits under another run's: its edges are drawn too.
        train_ax.fill_between(xs, q25, q75, color=colour, alpha=0.18, linewidth=0)
        train_ax.plot(xs, q25, color=colour, linewidth=0.7, alpha=0.8)
        train_ax.plot(xs, q75, color=colour, linewidth=0.7, alpha=0.8)
        train_ax.plot(xs, [r["train_max"] for r in rows], color=colour, linestyle=":", linewidth=1.4,
                      label=f"{label}: best member")
        tested = [r for r in rows if r.get("test_median") is not None]
        if tested:
            median = [r["test_median"] for r in tested]
            spread = [[m - r["test_q25"] for m, r in zip(median, tested)],
                      [r["test_q75"] - m for m, r in zip(median, tested)]]
            test_ax.errorbar([r[x] for r in tested], median, yerr=spread, fmt="o", color=colour, capsize=3,
                             markersize=4, label=label)
    train_ax.set(title="Training scores (median, 25-75 % band, best member dotted)", xlabel=X_AXES[x],
                 ylabel="score")
    test_ax.set(title="Test scores of the mean policy (median, 25-75 %)", xlabel=X_AXES[x], ylabel="score")
    for ax in (train_ax, test_ax):
        ax.grid(alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize="small")
    return fig

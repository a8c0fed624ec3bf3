"""Co-evolution curves in the layout of the paper's Fig. 6: both teams' training scores per iteration on
one axis (median, 25-75 % band), the two means head to head on the test seeds, and each team's win rate
against the current opponent and, with a pool, against past opponents. Several runs overlay, one line
style per run; colours are the teams' own."""

from __future__ import annotations

from pathlib import Path

from swarm_evolve.train import run_folder as rf
from swarm_evolve.train.plot import PlotError, read_run

STYLES = ("-", "--", ":", "-.")


def _teams(folder: Path) -> list[tuple[str, tuple]]:
    """(team, colour) in the mission's order, for the teams with a subfolder of metrics."""
    from swarm_evolve.mission import load_mission

    mission = load_mission(folder / rf.MISSION)
    teams = [(t.name, tuple(c / 255 for c in t.colour) if t.colour else None) for t in mission.teams
             if (folder / t.name / rf.METRICS_JSONL).exists()]
    if len(teams) != 2:
        raise PlotError(f"{folder}: a co-evolution run has metrics for two teams; found {len(teams)}")
    return teams


def plot_coevolution(folders: list[str | Path], out: str | Path, labels: list[str] | None = None) -> Path:
    import matplotlib

    matplotlib.use("Agg")  # files only; no display needed
    import matplotlib.pyplot as plt

    folders = [Path(f) for f in folders]
    labels = labels or [f.name for f in folders]
    fig, (train_ax, test_ax, win_ax) = plt.subplots(1, 3, figsize=(15, 4), constrained_layout=True)
    for n, (folder, label) in enumerate(zip(folders, labels)):
        style = STYLES[n % len(STYLES)]
        for team, colour in _teams(folder):
            rows = read_run(folder / team)
            name = f"{team} ({label})" if len(folders) > 1 else team
            it = [r["iteration"] for r in rows]
            line, = train_ax.plot(it, [r["train_median"] for r in rows], style, color=colour, label=name)
            train_ax.fill_between(it, [r["train_q25"] for r in rows], [r["train_q75"] for r in rows],
                                  color=line.get_color(), alpha=0.2, linewidth=0)
            tested = [r for r in rows if r.get("test_median") is not None]
            if tested:
                test_ax.plot([r["iteration"] for r in tested], [r["test_median"] for r in tested], style,
                             marker="o", color=line.get_color(), label=name)
            played = [r for r in rows if r.get("win_rate") is not None]
            win_ax.plot([r["iteration"] for r in played], [r["win_rate"] for r in played], style,
                        color=line.get_color(), label=f"{name} vs current")
            pooled = [r for r in rows if r.get("pool_win_rate") is not None]
            if pooled:
                win_ax.plot([r["iteration"] for r in pooled], [r["pool_win_rate"] for r in pooled], style,
                            marker=".", alpha=0.6, color=line.get_color(), label=f"{name} vs pool")
    train_ax.set(title="Training scores (median, 25-75 %)", xlabel="iteration", ylabel="team score")
    test_ax.set(title="Means head to head, test seeds (median)", xlabel="iteration", ylabel="team score")
    win_ax.set(title="Win rate of the samples", xlabel="iteration", ylabel="fraction won", ylim=(-0.02, 1.02))
    for ax in (train_ax, test_ax, win_ax):
        ax.grid(alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize="small")
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=120)
    plt.close(fig)
    return out


def check_same_kind(folders: list[str | Path], coevolution: list[bool]) -> None:
    if any(coevolution) and not all(coevolution):
        mixed = [str(f) for f, c in zip(folders, coevolution) if not c]
        raise PlotError(f"{', '.join(mixed)}: not co-evolution runs; plot them apart from the co-evolution ones")


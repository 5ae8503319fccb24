"""The paper's figures from a spec's runs: Fig. 5 (one learning trial per algorithm), Fig. 6 (seed-averaged
total reward), Fig. 7 (the EABE ablation), Fig. 8 (the best evaluation's path), in the report's window.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from sb3_mpqdpg.experiments.spec import Spec
from sb3_mpqdpg.experiments.folders import read_best_eval
from sb3_mpqdpg.experiments.tables import best_of, read_run_eval, table_rows


def _cost(x: np.ndarray) -> np.ndarray:
    """-total reward, for a log axis (rewards here are never positive)."""
    return np.maximum(-np.asarray(x, dtype=np.float64), 1e-3)


def _smooth(x: np.ndarray, k: int) -> np.ndarray:
    if k <= 1 or len(x) < k:
        return x
    return np.convolve(x, np.ones(k) / k, mode="valid")


def _finish(fig, ax, path: Path, written: list[Path], legend_size: int = 8) -> None:
    """Grid, legend, layout; save to ``path`` and close."""
    import matplotlib.pyplot as plt

    ax.grid(alpha=0.3)
    if ax.get_legend_handles_labels()[0]:  # a figure with nothing to show yet (no evaluation kept, say) has no legend
        ax.legend(fontsize=legend_size)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    written.append(path)


def figures(spec: Spec, out: Path, folder: Path) -> list[Path]:
    """Figs. 5-8 of the paper (and the deterministic-evaluation curves) into ``folder``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows, _ = table_rows(spec, out)
    folder.mkdir(parents=True, exist_ok=True)
    written = []
    for trajectory in spec.trajectories:
        mine = {v: rows[(trajectory, v)] for v in spec.variants if (trajectory, v) in rows}
        if not mine:
            continue
        k = max(1, min(10, min(r.episodes for r in mine.values()) // 10))
        # Fig. 5: one trial per algorithm; Fig. 6: seed average with a min-max band
        for name, per_trial in (("fig5_learning_curves", True), ("fig6_performance", False)):
            fig, ax = plt.subplots(figsize=(8, 5))
            for i, (variant, row) in enumerate(mine.items()):
                if per_trial:
                    ax.plot(np.arange(1, row.episodes + 1), _cost(row.per_seed[0]), color=f"C{i}", lw=0.8, label=variant)
                else:
                    x = np.arange(1, row.episodes + 1)[k - 1 :]
                    ax.plot(
                        x,
                        _cost(_smooth(row.R, k)),
                        color=f"C{i}",
                        label=f"{variant} ({row.seeds} seed{'s' if row.seeds != 1 else ''})",
                    )
                    ax.fill_between(
                        x,
                        _cost(_smooth(row.per_seed.min(0), k)),
                        _cost(_smooth(row.per_seed.max(0), k)),
                        color=f"C{i}",
                        alpha=0.15,
                    )
            what = "one learning trial (seed of the first run)" if per_trial else (
                f"average total reward, {k}-episode moving mean, min-max over seeds")  # fmt: skip
            ax.set(xlabel="episode", ylabel="cost = -total reward (log)", yscale="log", title=f"{trajectory}: {what}")
            _finish(fig, ax, folder / f"{name}_{trajectory}.png", written)
        # Fig. 7: EABE against random critic selection
        pairs = [(v, e) for v in mine for e in mine
                 if spec.variants[v].get("hyperparams", {}).get("critic_selection") == "random"
                 and spec.variants[e]["algo"] == "mpqdpg" and spec.variants[e].get("hyperparams", {}).get("critic_selection", "eabe") == "eabe"
                 and {k2: w for k2, w in spec.variants[e].get("hyperparams", {}).items() if k2 != "critic_selection"}
                 == {k2: w for k2, w in spec.variants[v].get("hyperparams", {}).items() if k2 != "critic_selection"}]  # fmt: skip
        if pairs:
            fig, ax = plt.subplots(figsize=(8, 5))
            for i, (rand, eabe) in enumerate(pairs):
                for j, variant in enumerate((eabe, rand)):
                    row = mine[variant]
                    ax.plot(
                        np.arange(1, row.episodes + 1)[k - 1 :], _cost(_smooth(row.R, k)), color=f"C{2 * i + j}", label=variant
                    )
            ax.set(xlabel="episode", ylabel="cost = -average total reward (log)", yscale="log",
                   title=f"{trajectory}: EABE against random critic selection")  # fmt: skip
            _finish(fig, ax, folder / f"fig7_ablation_{trajectory}.png", written)
        # Fig. 8: the best evaluation trajectory of each variant; and the evaluation curves
        fig8, ax8 = plt.subplots(figsize=(7, 7))
        fig_e, ax_e = plt.subplots(figsize=(8, 5))
        drew_reference = False
        for i, variant in enumerate(mine):
            cfgs = [c for c in spec.runs() if c.trajectory == trajectory and c.variant == variant]
            evals = [(cfg, read_run_eval(cfg, out)) for cfg in cfgs]
            label = variant  # on the variant's first seed with evaluations (seed 0 may not have run yet)
            for _, (episodes, rewards) in evals:
                if len(episodes):
                    ax_e.plot(
                        episodes,
                        _cost(rewards),
                        color=f"C{i}",
                        lw=0.8,
                        alpha=0.8,
                        marker="." if len(episodes) == 1 else None,
                        label=label,
                    )
                    label = None
            found = [(cfg, best) for cfg, curve in evals if (best := best_of(*curve)) is not None]
            found = max(found, key=lambda item: item[1][0], default=None)  # the variant's best run (first of equals)
            if found is not None:
                best_cfg, (reward, episode) = found
                path = read_best_eval(best_cfg.folder(out))
                text = f"{variant} (eval reward {reward:.0f}, episode {episode})"
                if path is None or int(path["episode"]) != episode:  # best_eval.npz keeps the run's best path only
                    ax8.plot(
                        [],
                        [],
                        color=f"C{i}",
                        lw=1.2,
                        ls=":",
                        label=f"{text}: path not kept (the run went on past {best_cfg.episodes})",
                    )
                else:
                    if not drew_reference:
                        ax8.plot(path["reference"][:, 0], path["reference"][:, 1], "k--", lw=1.2, label="reference")
                        drew_reference = True
                    ax8.plot(path["state"][:, 0], path["state"][:, 1], color=f"C{i}", lw=1.2, label=text)
        ax8.set(xlabel="x (m)", ylabel="y (m)", title=f"{trajectory}: best deterministic evaluation of each variant")
        ax8.set_aspect("equal", adjustable="datalim")
        _finish(fig8, ax8, folder / f"fig8_best_trajectories_{trajectory}.png", written, legend_size=7)
        ax_e.set(xlabel="episode", ylabel="cost = -evaluation reward (log)", yscale="log",
                 title=f"{trajectory}: deterministic policy from fixed starts (every seed)")  # fmt: skip
        _finish(fig_e, ax_e, folder / f"eval_curves_{trajectory}.png", written)
    return written

"""Run a controller on a RemusTracking episode, measure it and plot it.

A controller is anything with SB3's ``predict(observation, state=None, episode_start=None,
deterministic=True)``: a trained ``MPQDPG``, SB3's ``DDPG``, or a classical controller. This
module composes the env and a controller; it is not part of the algorithm.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np


@dataclass
class EpisodeRecord:
    """One episode. ``state`` and ``reference`` have K + 1 rows (t_0 .. t_K); the per-step arrays
    (``tracking_error``: e_k, the error each reward charged; ``tau``; ``rewards``; ``observations``,
    what the controller was given at each step) have K rows."""

    t: np.ndarray
    state: np.ndarray
    reference: np.ndarray
    tracking_error: np.ndarray
    tau: np.ndarray
    rewards: np.ndarray
    diverged: bool
    observations: np.ndarray | None = None

    @property
    def total_reward(self) -> float:
        return float(self.rewards.sum())

    @property
    def error_norm(self) -> np.ndarray:
        return np.linalg.norm(self.tracking_error, axis=1)

    @property
    def rms_error(self) -> float:
        """RMS of |e_k| over the episode (m)."""
        return float(np.sqrt(np.mean(self.error_norm**2)))

    @property
    def max_error(self) -> float:
        return float(self.error_norm.max())

    def summary(self) -> dict[str, float]:
        return {"total_reward": self.total_reward, "rms_error": self.rms_error, "max_error": self.max_error}


def run_episode(controller: Any, env: gym.Env, seed: int | None = None, options: dict | None = None) -> EpisodeRecord:
    """Run one deterministic episode of ``controller`` on a RemusTracking ``env`` (not vectorised)."""
    obs, info = env.reset(seed=seed, options=options)
    times, states, refs = [info["t"]], [info["state"]], [info["reference"]]
    errors, taus, rewards, observations = [], [], [], []
    done, diverged = False, False
    while not done:
        observations.append(obs)
        action, _ = controller.predict(obs, deterministic=True)
        obs, reward, terminated, truncated, info = env.step(action)
        times.append(info["t"])
        states.append(info["state"])
        refs.append(info["reference"])
        errors.append(info["tracking_error"])
        taus.append(info["tau"])
        rewards.append(info.get("paper_reward", reward))  # eq. (15), whatever the env's training reward
        diverged = bool(info["diverged"])
        done = terminated or truncated
    return EpisodeRecord(
        np.array(times),
        np.array(states),
        np.array(refs),
        np.array(errors),
        np.array(taus),
        np.array(rewards),
        diverged,
        np.array(observations),
    )


def line_styles(n: int) -> list[tuple[str, str]]:
    """``n`` distinct (colour, line style) pairs: matplotlib's ten colours, solid, then the same ten
    dashed, dotted and dash-dotted (its colour cycle alone repeats from the eleventh line on)."""
    if n < 0:
        raise ValueError(f"n must be >= 0, got {n}")
    styles = ("-", "--", ":", "-.")
    if n > 10 * len(styles):
        raise ValueError(f"at most {10 * len(styles)} lines have distinct styles, got n={n}")
    return [(f"C{i % 10}", styles[i // 10]) for i in range(n)]


def plot_episodes(records: dict[str, EpisodeRecord], path: str | Path, title: str = "") -> Path:
    """Paper-style figure (as Figs. 8-12): path against the reference, x and y against time,
    tracking error, thrust and rudder. Several controllers share each panel, each in its own
    colour and line style (:func:`line_styles`), named once in a legend under the panels with its
    RMS tracking error."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 2, figsize=(12, 12))
    ax_path, ax_x, ax_y, ax_err, ax_thrust, ax_rudder = axes.ravel()
    first = next(iter(records.values()))
    ax_path.plot(first.reference[:, 0], first.reference[:, 1], "k--", lw=1.2, label="reference")
    ax_x.plot(first.t, first.reference[:, 0], "k--", lw=1.2, label="reference")
    ax_y.plot(first.t, first.reference[:, 1], "k--", lw=1.2, label="reference")
    for (name, rec), (color, style) in zip(records.items(), line_styles(len(records)), strict=True):
        label = f"{name} (RMS {rec.rms_error:.2f} m)"
        ax_path.plot(rec.state[:, 0], rec.state[:, 1], color=color, ls=style, lw=1.3, label=label)
        ax_path.plot(rec.state[0, 0], rec.state[0, 1], "o", color=color)
        ax_x.plot(rec.t, rec.state[:, 0], color=color, ls=style, lw=1.1)
        ax_y.plot(rec.t, rec.state[:, 1], color=color, ls=style, lw=1.1)
        ax_err.plot(rec.t[:-1], rec.error_norm, color=color, ls=style)
        ax_thrust.plot(rec.t[:-1], rec.tau[:, 0], color=color, ls=style, lw=0.9)
        ax_rudder.plot(rec.t[:-1], np.degrees(rec.tau[:, 1]), color=color, ls=style, lw=0.9)
    ax_path.set(xlabel="x (m)", ylabel="y (m)", title="path against the reference")
    ax_path.set_aspect("equal", adjustable="datalim")
    ax_x.set(xlabel="t (s)", ylabel="x (m)", title="x")
    ax_y.set(xlabel="t (s)", ylabel="y (m)", title="y")
    ax_err.set(xlabel="t (s)", ylabel="|e| (m)", title="tracking error", yscale="log")
    ax_thrust.set(xlabel="t (s)", ylabel="thrust (N)", title="thrust")
    ax_rudder.set(xlabel="t (s)", ylabel="rudder (deg)", title="rudder angle")
    for ax in axes.ravel():
        ax.grid(alpha=0.3)
    # one legend for the six panels, under them (the path panel holds every line once, with its RMS error)
    handles, labels = ax_path.get_legend_handles_labels()
    ncol = min(3, len(labels))
    rows = -(-len(labels) // ncol)
    bottom = 0.02 + 0.016 * rows
    fig.legend(handles, labels, loc="lower center", ncol=ncol, fontsize=9, frameon=False)
    if title:
        fig.suptitle(title)
    fig.tight_layout(rect=(0, bottom, 1, 1))
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path

"""Run a controller on a RemusTracking episode, measure it and plot it.

A controller is anything with SB3's ``predict(observation, state=None, episode_start=None,
deterministic=True)``: a trained ``MPQDPG``, SB3's ``DDPG``, or a classical controller. This
module composes the env and a controller; it is not part of the algorithm.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np

from envs.remus_tracking import step_periods

#: When the start's transient counts as over for :meth:`EpisodeRecord.settled` (s; ours): on RT1 every classical
#: controller and published agent is within 0.75 m of its reference from 10 s on, from each of the 20 random starts.
SETTLING_TIME = 20.0


@dataclass
class EpisodeRecord:
    """One episode. ``state`` and ``reference`` have K + 1 rows (t_0 .. t_K); the per-step arrays
    (``tracking_error``: e_k, the error each reward charged; ``tau``; ``rewards``; ``observations``,
    what the controller was given at each step) have K rows, one per control period (also where the env
    holds each action for several, ``action_repeat``)."""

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

    @property
    def tracking_cost(self) -> float:
        """Eq. (15)'s tracking term over the episode, sum_k e_k' e_k (m^2)."""
        return float(np.sum(self.error_norm**2))

    @property
    def effort_cost(self) -> float:
        """Eq. (15)'s effort term over the episode, sum_k tau_k' H tau_k: the total cost less its tracking part."""
        return -self.total_reward - self.tracking_cost

    def along_cross(self) -> tuple[np.ndarray, np.ndarray]:
        """Each step's error ``e_k`` in the reference's direction of travel over the step: the lag (along-track,
        positive when the vehicle is behind its reference point) and the offset (cross-track, positive to the
        left of the direction of travel), both ``[K]`` (m)."""
        travel = np.diff(self.reference, axis=0)
        travel /= np.maximum(np.linalg.norm(travel, axis=1, keepdims=True), 1e-12)
        error = self.tracking_error  # p - p_d
        return -np.sum(error * travel, axis=1), travel[:, 0] * error[:, 1] - travel[:, 1] * error[:, 0]

    def settled(self, after: float = SETTLING_TIME) -> dict[str, float]:
        """The error once the start's transient is over (steps with t_k >= ``after`` s), in the reference's
        direction of travel: ``settled_rms_error`` (m), ``lag`` (the mean along-track error, positive when the
        vehicle is behind its reference point) and ``offset`` (the mean cross-track error, positive to the
        left of the direction of travel). NaN where the episode ended before ``after``."""
        keep = self.t[:-1] >= after
        if not keep.any():
            return {"settled_rms_error": math.nan, "lag": math.nan, "offset": math.nan}
        lag, offset = (part[keep] for part in self.along_cross())
        return {
            "settled_rms_error": float(np.sqrt(np.mean(np.sum(self.tracking_error[keep] ** 2, axis=1)))),
            "lag": float(np.mean(lag)),
            "offset": float(np.mean(offset)),
        }

    def summary(self) -> dict[str, float]:
        return {"total_reward": self.total_reward, "rms_error": self.rms_error, "max_error": self.max_error,
                "tracking_cost": self.tracking_cost, "effort_cost": self.effort_cost, **self.settled()}  # fmt: skip


class _Recorder:
    """What one episode's steps leave in ``info``, gathered into an :class:`EpisodeRecord`."""

    def __init__(self, obs: np.ndarray, info: dict):
        self.obs = obs
        self.times, self.states, self.refs = [info["t"]], [info["state"]], [info["reference"]]
        self.errors, self.taus, self.rewards, self.observations = [], [], [], []
        self.diverged = False

    def step(self, obs: np.ndarray, reward: float, info: dict) -> None:
        for period in step_periods(info):  # one row per control period (action_repeat)
            self.observations.append(self.obs)
            self.times.append(period["t"])
            self.states.append(period["state"])
            self.refs.append(period["reference"])
            self.errors.append(period["tracking_error"])
            self.taus.append(period["tau"])
            self.rewards.append(period.get("paper_reward", reward))  # eq. (15), whatever the env's training reward
        self.obs = obs
        self.diverged = bool(info["diverged"])

    def record(self) -> EpisodeRecord:
        return EpisodeRecord(np.array(self.times), np.array(self.states), np.array(self.refs), np.array(self.errors),
                             np.array(self.taus), np.array(self.rewards), self.diverged, np.array(self.observations))  # fmt: skip


def run_episode(controller: Any, env: gym.Env, seed: int | None = None, options: dict | None = None) -> EpisodeRecord:
    """Run one deterministic episode of ``controller`` on a RemusTracking ``env``."""
    obs, info = env.reset(seed=seed, options=options)
    recorder = _Recorder(obs, info)
    done = False
    while not done:
        action, _ = controller.predict(recorder.obs, deterministic=True)
        obs, reward, terminated, truncated, info = env.step(action)
        recorder.step(obs, reward, info)
        done = terminated or truncated
    return recorder.record()


def run_episodes(controller: Any, env: gym.Env, starts: list[tuple[int | None, dict | None]]) -> list[EpisodeRecord]:
    """The episodes of ``starts`` (``(seed, options)`` pairs, as :func:`run_episode` takes them) side by side.

    Each start runs on its own copy of ``env``; at every step the episodes still running get their actions from
    one ``predict`` on the ``[N, obs]`` batch (a learned agent: one forward pass for all), and an episode that
    ends early (divergence) drops out of the batch. A classical controller acts through its ``batched`` view
    (one array expression for LOS-PID, a clone per env otherwise); one that has none (NMPC) runs the starts
    one after another. Each record is :func:`run_episode`'s for that start (classical controllers to 1e-9
    relative; a learned agent's batched matrix products may round differently: tests/test_batched_evaluation.py).
    """
    import copy

    if len(starts) > 1:
        envs = [copy.deepcopy(_without_checkers(env)) for _ in starts]
        if not hasattr(controller, "batched"):  # a learned agent: its own predict on the batch
            return _side_by_side(_batch_predict(controller), envs, starts)
        batched = controller.batched(envs)
        if batched is not None:
            return _side_by_side(batched.act, envs, starts)
    return [run_episode(controller, env, seed=seed, options=options) for seed, options in starts]


def _without_checkers(env: gym.Env) -> gym.Env:
    """``env`` without the wrappers ``gym.make`` adds that only check calls (they change no observation,
    reward or ending): a step costs ~9 us, and they add ~0.5 us to each."""
    from gymnasium.wrappers import OrderEnforcing, PassiveEnvChecker

    while isinstance(env, (OrderEnforcing, PassiveEnvChecker)):
        env = env.env
    return env


def _batch_predict(model: Any) -> Callable[[list[int], np.ndarray], np.ndarray]:
    """``model.predict(observations, deterministic=True)`` on an ``[N, obs]`` batch, for every step of a batched
    rollout: an SB3 policy on Box spaces goes straight to its ``_predict`` (what ``predict`` runs, without the
    per-call switch to eval mode, the API checks and the reshaping, a third of a 20-start predict's time); the
    actions are ``predict``'s to the bit (tests/test_batched_evaluation.py). Anything else calls ``predict``."""
    from gymnasium import spaces

    policy = getattr(model, "policy", None)
    box = isinstance(getattr(policy, "observation_space", None), spaces.Box)
    if not (box and isinstance(policy.action_space, spaces.Box) and len(policy.observation_space.shape) == 1):
        return lambda _active, observations: model.predict(observations, deterministic=True)[0]
    import torch as th

    policy.set_training_mode(False)
    low, high, shape = policy.action_space.low, policy.action_space.high, policy.action_space.shape

    def act(_active: list[int], observations: np.ndarray) -> np.ndarray:
        with th.no_grad():
            actions = policy._predict(th.as_tensor(observations, device=policy.device), deterministic=True)
        actions = actions.cpu().numpy().reshape((-1, *shape))
        return policy.unscale_action(actions) if policy.squash_output else np.clip(actions, low, high)

    return act


def _side_by_side(
    act: Callable[[list[int], np.ndarray], np.ndarray], envs: list[gym.Env], starts: list
) -> list[EpisodeRecord]:
    recorders = [_Recorder(*e.reset(seed=seed, options=options)) for e, (seed, options) in zip(envs, starts, strict=True)]
    active = list(range(len(starts)))
    while active:
        actions = act(active, np.stack([recorders[i].obs for i in active]))
        still = []
        for i, action in zip(active, actions, strict=True):
            obs, reward, terminated, truncated, info = envs[i].step(action)
            recorders[i].step(obs, reward, info)
            if not (terminated or truncated):
                still.append(i)
        active = still
    return [r.record() for r in recorders]


def phases(records: list[EpisodeRecord], window: float = 10.0) -> list[dict[str, float]]:
    """Where along the episode the error is: for each ``window`` seconds of time (t_k in [t0, t0 + window)),
    over every step of ``records`` in it, the RMS error, the mean and RMS lag and offset
    (:meth:`EpisodeRecord.along_cross`) and the tracking cost per episode (``sum e_k' e_k`` / episodes)."""
    if not (isinstance(window, (int, float)) and math.isfinite(window) and window > 0):
        raise ValueError(f"window must be a positive number of seconds, got {window!r}")
    if not records:
        raise ValueError("phases needs at least one episode")
    t = np.concatenate([r.t[:-1] for r in records])
    lag, offset = (np.concatenate(parts) for parts in zip(*(r.along_cross() for r in records), strict=True))
    error2 = np.concatenate([r.error_norm**2 for r in records])
    rows = []
    for k in range(math.ceil((t.max() + 1e-9) / window)):
        keep = (t >= k * window - 1e-9) & (t < (k + 1) * window - 1e-9)
        if not keep.any():
            continue
        rows.append({"t_start": k * window, "t_end": (k + 1) * window,
                     "rms_error": float(np.sqrt(np.mean(error2[keep]))),
                     "lag": float(np.mean(lag[keep])), "rms_lag": float(np.sqrt(np.mean(lag[keep] ** 2))),
                     "offset": float(np.mean(offset[keep])), "rms_offset": float(np.sqrt(np.mean(offset[keep] ** 2))),
                     "tracking_cost": float(np.sum(error2[keep]) / len(records))})  # fmt: skip
    return rows


def plot_phases(rows: dict[str, list[dict[str, float]]], path: str | Path, title: str = "") -> Path:
    """:func:`phases` of several controllers side by side: RMS lag and RMS offset against time (log scale)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(12, 5), sharey=True)
    for (name, phase), (color, style) in zip(rows.items(), line_styles(len(rows)), strict=True):
        middle = [0.5 * (row["t_start"] + row["t_end"]) for row in phase]
        for ax, key in zip(axes, ("rms_lag", "rms_offset"), strict=True):
            ax.plot(middle, [row[key] for row in phase], color=color, ls=style, marker="o", ms=3, label=name)
    axes[0].set(xlabel="t (s)", ylabel="RMS over the starts (m)", title="along-track error (lag)", yscale="log")
    axes[1].set(xlabel="t (s)", title="cross-track error (offset)")
    for ax in axes:
        ax.grid(alpha=0.3, which="both")
    handles, labels = axes[0].get_legend_handles_labels()
    ncol = min(4, len(labels))
    fig.legend(handles, labels, loc="lower center", ncol=ncol, fontsize=9, frameon=False)
    if title:
        fig.suptitle(title)
    fig.tight_layout(rect=(0, 0.03 + 0.05 * -(-len(labels) // ncol), 1, 1))
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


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

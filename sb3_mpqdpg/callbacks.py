"""TensorBoard monitoring of tracking quality on RemusTracking, for plain SB3 code and zoo runs.

- :class:`TrackingMetricsCallback`: per finished training episode, its total reward, the RMS and
  max tracking error, the mean |tau| of each input and the fraction of steps each input spent in
  saturation (tags ``tracking/*``, one point per episode, x axis = timesteps).
- :class:`TrackingEvalCallback`: every ``eval_freq`` steps, one deterministic episode (no noise)
  from a fixed start: the same figures under ``eval_tracking/*`` and a figure of the vehicle's path
  against the reference (``eval_tracking/trajectory``, SB3's ``Figure``).
- :class:`BestTrackingCallback`: every ``eval_freq`` steps, the deterministic policy on a set of seeded
  starts side by side, and the best policy so far saved (as SB3's ``EvalCallback`` keeps ``best_model.zip``).

Both read only what the env puts in ``info`` (``tracking_error``, ``tau``); they know nothing of
the algorithm.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.logger import Figure, TensorBoardOutputFormat

from envs.remus_tracking import step_periods
from envs.trajectories import PAPER_FIXED_START
from sb3_mpqdpg.rollout import EpisodeRecord, run_episode, run_episodes

#: A value within this relative distance of its bound counts as saturated (float32 action bounds).
SATURATION_RTOL = 1e-6


def episode_metrics(errors: np.ndarray, taus: np.ndarray, low: np.ndarray, high: np.ndarray) -> dict[str, float]:
    """Tracking metrics of one episode from its per-step errors ``[K, 2]`` and inputs ``[K, 2]``."""
    norms = np.linalg.norm(errors, axis=1)
    tol = SATURATION_RTOL * np.maximum(np.abs(low), np.abs(high))
    saturated = (taus <= low + tol) | (taus >= high - tol)  # [K, 2]
    return {
        "rms_error": float(np.sqrt(np.mean(norms**2))),
        "max_error": float(norms.max()),
        "mean_abs_thrust": float(np.mean(np.abs(taus[:, 0]))),
        "mean_abs_rudder": float(np.mean(np.abs(taus[:, 1]))),
        "thrust_saturation_fraction": float(saturated[:, 0].mean()),
        "rudder_saturation_fraction": float(saturated[:, 1].mean()),
    }


class TrackingMetricsCallback(BaseCallback):
    """Log tracking quality per finished training episode (works with any number of envs).

    With a TensorBoard output the values are written once per episode (x = timesteps); without
    one they are averaged into the next log dump (``logger.record_mean``).
    """

    def _init_callback(self) -> None:
        n = self.training_env.num_envs
        self._errors: list[list[np.ndarray]] = [[] for _ in range(n)]
        self._taus: list[list[np.ndarray]] = [[] for _ in range(n)]
        self._rewards = np.zeros(n)
        space = self.training_env.action_space
        self._low, self._high = space.low.astype(np.float64), space.high.astype(np.float64)
        self._writer = next((f.writer for f in self.logger.output_formats if isinstance(f, TensorBoardOutputFormat)), None)

    def _on_step(self) -> bool:
        infos: list[dict[str, Any]] = self.locals["infos"]
        rewards, dones = self.locals["rewards"], self.locals["dones"]
        for i, info in enumerate(infos):
            if "tracking_error" not in info:
                continue
            for period in step_periods(info):  # every control period (action_repeat)
                self._errors[i].append(period["tracking_error"])
                self._taus[i].append(period["tau"])
            self._rewards[i] += info.get("paper_reward", rewards[i])  # eq. (15), whatever the training reward
            if dones[i]:
                metrics = episode_metrics(np.array(self._errors[i]), np.array(self._taus[i]), self._low, self._high)
                metrics["episode_reward"] = float(self._rewards[i])
                self._log(metrics)
                self._errors[i], self._taus[i], self._rewards[i] = [], [], 0.0
        return True

    def _log(self, metrics: dict[str, float]) -> None:
        for key, value in metrics.items():
            if self._writer is not None:
                self._writer.add_scalar(f"tracking/{key}", value, self.num_timesteps)
            else:
                self.logger.record_mean(f"tracking/{key}", value)
        if self._writer is not None:
            self._writer.flush()


def _evaluation_env(callback: Any) -> gym.Env:
    """The env an evaluation callback runs on: its ``env_id`` and ``env_kwargs``, by default the training env's id
    and keyword arguments (which it then keeps as its own)."""
    if callback.env_id is None:
        spec = callback.training_env.get_attr("spec")[0]
        if spec is None:
            raise ValueError(f"{type(callback).__name__} needs env_id: the training env has no registered spec")
        callback.env_id, callback.env_kwargs = spec.id, {**spec.kwargs, **callback.env_kwargs}
    return gym.make(callback.env_id, **callback.env_kwargs)


class TrackingEvalCallback(BaseCallback):
    """Every ``eval_freq`` steps, run the deterministic policy for one episode and log how it tracks.

    :param eval_freq: evaluate every this many calls of the callback (env steps per env)
    :param env_id: the env to evaluate on; by default the training env's id and keyword arguments
    :param env_kwargs: keyword arguments for ``gym.make(env_id)``
    :param start: fixed initial state ``{"eta": [...], "phi": [...]}`` (``reset(options=...)``); by
        default the paper's PIDNN/RBF-NN start on RT1, ``eta = [16, -1, pi/3], phi = [1, 0.1, 0]``,
        for RT1, and a random start with ``seed`` otherwise
    :param seed: seed of the evaluation env's reset
    :param figure: also log the path-against-reference figure
    """

    def __init__(self, eval_freq: int = 10_000, env_id: str | None = None, env_kwargs: dict | None = None,
                 start: dict | None = None, seed: int = 0, figure: bool = True, verbose: int = 0):  # fmt: skip
        super().__init__(verbose)
        if eval_freq < 1:
            raise ValueError(f"eval_freq must be >= 1, got {eval_freq}")
        self.eval_freq = eval_freq
        self.env_id, self.env_kwargs = env_id, dict(env_kwargs or {})
        self.start, self.seed, self.figure = start, seed, figure
        self.last_record: EpisodeRecord | None = None

    def _init_callback(self) -> None:
        self.eval_env = _evaluation_env(self)
        if self.start is None and getattr(self.eval_env.unwrapped, "trajectory_name", None) == "RT1":
            self.start = PAPER_FIXED_START

    def _on_step(self) -> bool:
        if self.n_calls % self.eval_freq == 0:
            self.evaluate()
        return True

    def evaluate(self) -> EpisodeRecord:
        record = run_episode(self.model, self.eval_env, seed=self.seed, options=self.start)
        space = self.eval_env.action_space
        metrics = episode_metrics(
            record.tracking_error, record.tau, space.low.astype(np.float64), space.high.astype(np.float64)
        )
        metrics["episode_reward"] = record.total_reward
        for key, value in metrics.items():
            self.logger.record(f"eval_tracking/{key}", value)
        if self.figure:
            self.logger.record("eval_tracking/trajectory", Figure(self._path_figure(record), close=True),
                               exclude=("stdout", "log", "json", "csv"))  # fmt: skip
        if self.verbose:
            print(
                f"eval at {self.num_timesteps} steps: total reward {record.total_reward:.1f}, RMS error {record.rms_error:.2f} m"
            )
        self.logger.dump(self.num_timesteps)  # as SB3's EvalCallback: written at the right timestep
        self.last_record = record
        return record

    def _path_figure(self, record: EpisodeRecord):
        from matplotlib.figure import Figure as MplFigure

        fig = MplFigure(figsize=(5, 5))
        ax = fig.add_subplot(1, 1, 1)
        ax.plot(record.reference[:, 0], record.reference[:, 1], "k--", lw=1, label="reference")
        ax.plot(record.state[:, 0], record.state[:, 1], "C0", lw=1.4, label="REMUS")
        ax.plot(record.state[0, 0], record.state[0, 1], "C0o")
        ax.set_aspect("equal", adjustable="datalim")
        ax.set(xlabel="x (m)", ylabel="y (m)", title=f"{self.num_timesteps} steps: RMS error {record.rms_error:.2f} m")
        ax.legend(loc="upper right")
        return fig

    def _on_training_end(self) -> None:
        self.eval_env.close()


class BestTrackingCallback(BaseCallback):
    """Every ``eval_freq`` steps, the deterministic policy on the starts ``reset(seed=s)`` for s in ``seeds``, run
    side by side (:func:`sb3_mpqdpg.rollout.run_episodes`); the model is saved to ``save_path`` whenever their mean
    total reward (eq. 15's, whatever the training reward) is the best so far.

    The best mean and its step are kept in ``<save_path>.json`` beside the model, so a resumed run (the same
    ``save_path``) goes on comparing with the best policy before it. Logged: ``eval_tracking/mean_reward``,
    ``eval_tracking/best_mean_reward``.

    :param eval_freq: evaluate every this many calls of the callback (env steps per env)
    :param seeds: the starts' seeds (e.g. ``range(100, 120)``)
    :param save_path: where the best model goes (``.zip`` added by SB3 if missing)
    :param env_id: the env to evaluate on; by default the training env's id and keyword arguments
    :param env_kwargs: keyword arguments for ``gym.make(env_id)``
    """

    def __init__(self, eval_freq: int, seeds: list[int] | range, save_path: str | Path, env_id: str | None = None,
                 env_kwargs: dict | None = None, verbose: int = 0):  # fmt: skip
        super().__init__(verbose)
        if eval_freq < 1:
            raise ValueError(f"eval_freq must be >= 1, got {eval_freq}")
        self.seeds = [int(seed) for seed in seeds]
        if not self.seeds:
            raise ValueError("seeds must name at least one start")
        self.eval_freq = eval_freq
        self.save_path = Path(save_path if str(save_path).endswith(".zip") else f"{save_path}.zip")
        self.env_id, self.env_kwargs = env_id, dict(env_kwargs or {})
        self.record_path = self.save_path.with_suffix(".json")
        self.best_mean_reward, self.best_timesteps = -np.inf, None
        if self.record_path.exists():
            kept = json.loads(self.record_path.read_text())
            self.best_mean_reward, self.best_timesteps = float(kept["mean_reward"]), int(kept["timesteps"])

    def _init_callback(self) -> None:
        self.eval_env = _evaluation_env(self)
        self.save_path.parent.mkdir(parents=True, exist_ok=True)

    def _on_step(self) -> bool:
        if self.n_calls % self.eval_freq == 0:
            self.evaluate()
        return True

    def evaluate(self) -> float:
        records = run_episodes(self.model, self.eval_env, [(seed, None) for seed in self.seeds])
        mean = float(np.mean([record.total_reward for record in records]))
        if mean > self.best_mean_reward:
            self.best_mean_reward, self.best_timesteps = mean, int(self.num_timesteps)
            self.model.save(self.save_path)
            self.record_path.write_text(json.dumps({"mean_reward": mean, "timesteps": self.best_timesteps,
                                                    "seeds": self.seeds}, indent=1))  # fmt: skip
        self.logger.record("eval_tracking/mean_reward", mean)
        self.logger.record("eval_tracking/best_mean_reward", self.best_mean_reward)
        if self.verbose:
            print(f"eval at {self.num_timesteps} steps: mean total reward {mean:.1f} over {len(self.seeds)} starts "
                  f"(best {self.best_mean_reward:.1f} at {self.best_timesteps} steps)")  # fmt: skip
        return mean

    def _on_training_end(self) -> None:
        self.eval_env.close()

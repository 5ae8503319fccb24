"""rl_zoo3 launcher that knows MPQ-DPG: ``python -m sb3_mpqdpg.zoo {train,enjoy,optimize} ...``.

    python -m sb3_mpqdpg.zoo train --algo mpqdpg --env RemusTracking-RT1-v0 \\
        --conf-file zoo_configs/mpqdpg.yml -n 20000 --tensorboard-log runs --seed 0
    python -m sb3_mpqdpg.zoo enjoy --algo mpqdpg --env RemusTracking-RT1-v0 -f logs --no-render
    python -m sb3_mpqdpg.zoo optimize --algo mpqdpg --env RemusTracking-RT1-v0 \\
        --conf-file zoo_configs/mpqdpg.yml -n 5000 --n-trials 20 --storage sqlite:///mpqdpg.db

(also installed as the console script ``sb3-mpqdpg-zoo``). Following the maintainers' route for
third-party algorithms (their SBX guide), the launcher adds to rl_zoo3's tables before handing
every flag to rl_zoo3 unchanged:

- ``mpqdpg`` (:class:`~sb3_mpqdpg.MPQDPG`) and ``ddpg_paper`` (:class:`~sb3_mpqdpg.baselines.PaperDDPG`,
  SB3's DDPG with the paper's two learning rates) to ``rl_zoo3.utils.ALGOS``;
- their Optuna samplers to ``rl_zoo3.hyperparams_opt`` (``optimize``);
- ``noise_dt`` as a hyper-parameter next to ``noise_type``/``noise_std``: rl_zoo3 builds an
  Ornstein-Uhlenbeck noise with SB3's default dt = 1e-2; the paper's process has dt = 1;
- ``noise_anneal: {start: S, end: E, final_scale: F}`` (ours): the noise at full scale for S samples, then
  scaled down linearly to F at sample E (:class:`~sb3_mpqdpg.common.noise.AnnealedActionNoise`);
- ``mirror_probability: p`` (ours): each replayed transition mirrored with probability p, for an env with
  ``mirror_signs()`` (:class:`~sb3_mpqdpg.common.symmetry.MirroredReplayBuffer`);
- ``actor_learning_rate: lin_X`` (MPQ-DPG's and ``ddpg_paper``'s actor learning rate) as rl_zoo3's ``lin_X``
  for ``learning_rate``: ``X`` brought down linearly to 0 over the run (:func:`learning_rate_schedules`);
- ``env_kwargs`` in a config's env block (e.g. ``zoo_configs/mpqdpg_tracking.yml``): ``train`` passes
  them as rl_zoo3's ``--env-kwargs`` (so they are saved in the run's ``args.yml``, which ``enjoy``
  reads back) unless the command line gives ``--env-kwargs`` itself; they never reach the model.

Importing this module also registers the RemusTracking envs. Everything runs with denormal floats
flushed to zero, for every algorithm alike (see ``sb3_mpqdpg.common.denormals``).
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import numpy as np
import optuna
from stable_baselines3.common.noise import NormalActionNoise, OrnsteinUhlenbeckActionNoise

import sb3_mpqdpg  # noqa: F401  (registers the env ids)
from sb3_mpqdpg.algorithms import algorithm_class
from sb3_mpqdpg.common.denormals import flush_denormals
from sb3_mpqdpg.common.noise import annealed, noise_sigma
from sb3_mpqdpg.common.symmetry import mirrored_replay_buffer
from sb3_mpqdpg.mpqdpg import ornstein_uhlenbeck_noise

COMMANDS = ("train", "enjoy", "optimize")


def sample_mpqdpg_params(trial: optuna.Trial, n_actions: int, n_envs: int, additional_args: dict) -> dict[str, Any]:
    """Optuna sampler over MPQ-DPG's own hyper-parameters (in rl_zoo3's sampler format)."""
    from rl_zoo3.hyperparams_opt import convert_offpolicy_params

    hyperparams: dict[str, Any] = {
        "n_actors": trial.suggest_int("n_actors", 1, 6),
        "n_critics": trial.suggest_int("n_critics", 2, 6),
        "critic_selection": trial.suggest_categorical("critic_selection", ["eabe", "random"]),
        "learning_rate": trial.suggest_float("learning_rate", 1e-5, 3e-3, log=True),
        "actor_learning_rate": trial.suggest_float("actor_learning_rate", 1e-5, 1e-3, log=True),
        "critic_weight_decay": trial.suggest_categorical("critic_weight_decay", [0.0, 1e-4, 1e-3, 1e-2]),
        "one_minus_gamma": trial.suggest_float("one_minus_gamma", 1e-4, 0.03, log=True),
        "batch_size_pow": trial.suggest_int("batch_size_pow", 5, 8),
        "net_arch": trial.suggest_categorical("net_arch", ["small", "medium", "big"]),
    }
    noise_type = trial.suggest_categorical("noise_type", ["ornstein-uhlenbeck", "normal", None])
    noise_std = trial.suggest_float("noise_std", 0.05, 0.6)
    if noise_type == "ornstein-uhlenbeck":
        hyperparams["action_noise"] = ornstein_uhlenbeck_noise(n_actions, sigma=noise_std)
    elif noise_type == "normal":
        hyperparams["action_noise"] = NormalActionNoise(np.zeros(n_actions), noise_std * np.ones(n_actions))
    else:
        hyperparams["action_noise"] = None
    return convert_offpolicy_params(hyperparams)


def _with_noise_dt(preprocess):
    """Wrap ``ExperimentManager._preprocess_action_noise`` so that ``noise_dt`` sets the OU time step,
    ``noise_anneal`` anneals the noise and a per-action ``noise_std`` list is checked first."""

    def wrapper(self, hyperparams, saved_hyperparams, env):
        hyperparams.pop("env_kwargs", None)  # the env's, passed as --env-kwargs by main()
        noise_dt = hyperparams.pop("noise_dt", None)
        anneal = hyperparams.pop("noise_anneal", None)
        mirror = hyperparams.pop("mirror_probability", None)
        if mirror is not None:  # ours: the env's mirror symmetry in the replay buffer's samples
            hyperparams.update(mirrored_replay_buffer(env, mirror))
        hyperparams = learning_rate_schedules(hyperparams)  # rl_zoo3 converts learning_rate only
        if hyperparams.get("noise_std") is not None:  # a list: one per action (ours); rl_zoo3 broadcasts it
            noise_sigma(hyperparams["noise_std"], env.action_space.shape[0])
        hyperparams = preprocess(self, hyperparams, saved_hyperparams, env)
        if noise_dt is not None:
            noise = hyperparams.get("action_noise")
            if not isinstance(noise, OrnsteinUhlenbeckActionNoise):
                raise ValueError("noise_dt needs noise_type: ornstein-uhlenbeck")
            noise._dt = float(noise_dt)
        if anneal is not None:
            hyperparams["action_noise"] = annealed(hyperparams.get("action_noise"), anneal)
        return hyperparams

    wrapper._sb3_mpqdpg = True  # type: ignore[attr-defined]
    return wrapper


SCHEDULED_RATES = ("learning_rate", "actor_learning_rate")


def learning_rate_schedules(params: dict[str, Any]) -> dict[str, Any]:
    """``params`` with each learning rate written ``"lin_X"`` (rl_zoo3's format) as rl_zoo3's linear schedule:
    ``X`` at the start, brought down linearly to 0 at the run's end (SB3's progress remaining, so a resumed run
    goes on where it stopped). Floats and schedules pass unchanged; any other string is a ``ValueError``."""
    from rl_zoo3.utils import SimpleLinearSchedule

    out = dict(params)
    for key in SCHEDULED_RATES:
        value = out.get(key)
        if not isinstance(value, str):
            continue
        kind, _, initial = value.partition("_")
        try:
            rate = float(initial)
        except ValueError:
            rate = None
        if kind != "lin" or rate is None or not 0 < rate < float("inf"):
            raise ValueError(
                f"{key}={value!r}: a learning rate is a positive number or 'lin_X' (X > 0, "
                "brought down linearly to 0 over the run)"
            )
        out[key] = SimpleLinearSchedule(rate)
    return out


def register_with_zoo() -> None:
    """Make ``mpqdpg`` and ``ddpg_paper`` known algorithms of rl_zoo3 (idempotent)."""
    import rl_zoo3.exp_manager
    import rl_zoo3.hyperparams_opt
    import rl_zoo3.utils
    from rl_zoo3.hyperparams_opt import sample_td3_params

    # rl_zoo3.train, .enjoy and .exp_manager imported these very dicts by name
    for name in ("mpqdpg", "ddpg_paper"):  # ours; rl_zoo3 has ddpg and td3
        rl_zoo3.utils.ALGOS[name] = algorithm_class(name)
    rl_zoo3.hyperparams_opt.HYPERPARAMS_SAMPLER["mpqdpg"] = sample_mpqdpg_params
    rl_zoo3.hyperparams_opt.HYPERPARAMS_SAMPLER["ddpg_paper"] = sample_td3_params
    rl_zoo3.hyperparams_opt.HYPERPARAMS_CONVERTER["mpqdpg"] = rl_zoo3.hyperparams_opt.convert_offpolicy_params
    rl_zoo3.hyperparams_opt.HYPERPARAMS_CONVERTER["ddpg_paper"] = rl_zoo3.hyperparams_opt.convert_offpolicy_params
    manager = rl_zoo3.exp_manager.ExperimentManager
    if not getattr(manager._preprocess_action_noise, "_sb3_mpqdpg", False):
        manager._preprocess_action_noise = _with_noise_dt(manager._preprocess_action_noise)


def main(argv: list[str] | None = None) -> None:
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] not in COMMANDS:
        sys.stderr.write(f"usage: python -m sb3_mpqdpg.zoo {{{','.join(COMMANDS)}}} [rl_zoo3 flags ...]\n")
        raise SystemExit(2)
    command, rest = argv[0], argv[1:]
    register_with_zoo()
    import rl_zoo3.enjoy
    import rl_zoo3.train

    if command == "optimize":
        command, rest = "train", ["-optimize", *rest]
    if command == "train":
        rest = with_config_env_kwargs(rest)
    sys.argv = [f"sb3_mpqdpg.zoo {command}", *rest]
    with flush_denormals(True):
        if command == "train":
            rl_zoo3.train.train()
        else:
            rl_zoo3.enjoy.enjoy()


def _flag_value(argv: list[str], *names: str) -> str | None:
    for i, arg in enumerate(argv):
        for name in names:
            if arg == name and i + 1 < len(argv):
                return argv[i + 1]
            if arg.startswith(name + "="):
                return arg.split("=", 1)[1]
    return None


def config_env_kwargs(conf_file: str | Path, env_id: str) -> dict[str, Any]:
    """The ``env_kwargs`` of ``env_id``'s block in a zoo config (``{}`` where it has none)."""
    import yaml

    with open(conf_file) as f:
        blocks = yaml.safe_load(f) or {}
    env_kwargs = (blocks.get(env_id) or {}).get("env_kwargs") or {}
    if not isinstance(env_kwargs, dict):
        raise ValueError(f"{conf_file}: env_kwargs of {env_id!r} must be a mapping, got {env_kwargs!r}")
    return dict(env_kwargs)


def with_config_env_kwargs(argv: list[str]) -> list[str]:
    """rl_zoo3 ``train`` flags with the config block's ``env_kwargs`` added as ``--env-kwargs key:value``
    (values as Python literals, as rl_zoo3's ``StoreDict`` reads them), unless ``--env-kwargs`` is given."""
    conf, env_id = _flag_value(argv, "--conf-file", "-conf"), _flag_value(argv, "--env")
    if conf is None or env_id is None or "--env-kwargs" in argv or not conf.endswith((".yml", ".yaml")):
        return argv
    env_kwargs = config_env_kwargs(conf, env_id)
    if not env_kwargs:
        return argv
    return [*argv, "--env-kwargs", *(f"{key}:{value!r}" for key, value in env_kwargs.items())]


def load_hyperparams(
    conf_file: str | Path, env_id: str, n_actions: int, overrides: dict[str, Any] | None = None, env: Any = None
) -> dict[str, Any]:
    """The constructor keyword arguments of one env block of a zoo config, as rl_zoo3 would build them.

    Handles what this project's configs use: ``policy_kwargs`` (a Python string), ``lin_X`` learning rates
    (:func:`learning_rate_schedules`), ``noise_type`` /
    ``noise_std`` / ``noise_dt`` / ``noise_anneal`` (to an ``ActionNoise``), ``mirror_probability`` (to the replay
    buffer of :func:`~sb3_mpqdpg.common.symmetry.mirrored_replay_buffer`, from ``env``'s ``mirror_signs()``), and drops what belongs to the launcher
    (``n_timesteps``, ``policy``, ``callback``). ``overrides`` are merged into the block first, as
    rl_zoo3's ``-params`` would (so ``{"noise_dt": 0.01}`` changes the noise); the block's ``env_kwargs``
    are the env's (:func:`config_env_kwargs`), not the model's. Scripts (the experiment
    runner) read the configs through this, so the hyper-parameters live only in ``zoo_configs/`` and
    the class defaults.
    """
    import yaml
    from torch import nn  # noqa: F401  (names for policy_kwargs strings, as in rl_zoo3)

    with open(conf_file) as f:
        blocks = yaml.safe_load(f)
    if env_id not in blocks:
        raise ValueError(f"{conf_file} has no block for {env_id!r} (it has {sorted(blocks)})")
    params = {**blocks[env_id], **(overrides or {})}
    for key in ("n_timesteps", "policy", "callback", "env_kwargs"):  # env_kwargs: config_env_kwargs
        params.pop(key, None)
    unsupported = {"normalize", "n_envs", "frame_stack", "env_wrapper", "vec_env_wrapper"} & set(params)
    if unsupported:
        raise ValueError(f"{conf_file}: {sorted(unsupported)} are not supported outside rl_zoo3")
    if isinstance(params.get("policy_kwargs"), str):
        params["policy_kwargs"] = eval(params["policy_kwargs"])
    noise_type = params.pop("noise_type", None)
    noise_std = params.pop("noise_std", None)
    noise_dt = params.pop("noise_dt", None)
    if noise_type is not None:
        if noise_std is None:
            raise ValueError(f"{conf_file}: noise_type needs noise_std")
        if "ornstein-uhlenbeck" in noise_type:
            params["action_noise"] = ornstein_uhlenbeck_noise(
                n_actions, sigma=noise_std, dt=1e-2 if noise_dt is None else noise_dt
            )
        elif "normal" in noise_type:
            params["action_noise"] = NormalActionNoise(np.zeros(n_actions), noise_sigma(noise_std, n_actions))
        else:
            raise ValueError(f"{conf_file}: unknown noise_type {noise_type!r}")
    anneal = params.pop("noise_anneal", None)
    if anneal is not None:
        params["action_noise"] = annealed(params.get("action_noise"), anneal)
    mirror = params.pop("mirror_probability", None)
    if mirror is not None:
        if env is None:
            raise ValueError(f"{conf_file}: mirror_probability needs the env (load_hyperparams(..., env=env))")
        params.update(mirrored_replay_buffer(env, mirror))
    return learning_rate_schedules(params)


if __name__ == "__main__":
    main()

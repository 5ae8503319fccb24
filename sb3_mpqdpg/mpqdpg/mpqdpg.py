from __future__ import annotations

import os
from collections.abc import Sequence
from typing import Any, ClassVar, NamedTuple, TypeVar

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.buffers import ReplayBuffer
from stable_baselines3.common.noise import ActionNoise, OrnsteinUhlenbeckActionNoise
from stable_baselines3.common.off_policy_algorithm import OffPolicyAlgorithm
from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.type_aliases import GymEnv, MaybeCallback, ReplayBufferSamples, Schedule
from stable_baselines3.common.utils import FloatSchedule, update_learning_rate
from torch.nn import functional as F

from sb3_mpqdpg.common.denormals import flush_denormals
from sb3_mpqdpg.common.noise import noise_sigma
from sb3_mpqdpg.common.validation import is_count
from sb3_mpqdpg.mpqdpg.policies import (
    ActorEnsemble,
    CriticEnsemble,
    MlpPolicy,
    MPQDPGPolicy,
    check_action_bounding,
    check_actor_averaging,
    check_ensemble_sizes,
    check_preactivation_penalty,
    check_target_tau,
)

SelfMPQDPG = TypeVar("SelfMPQDPG", bound="MPQDPG")

CRITIC_SELECTIONS = ("eabe", "random")

#: The paper's training budget: 1500 episodes of 1000 steps (Section V).
PAPER_TOTAL_TIMESTEPS = 1_500_000
#: |tanh output| above which ``train/actor_saturation`` counts an action component as saturated (ours)
SATURATION_LEVEL = 0.99


def ornstein_uhlenbeck_noise(
    action_dim: int, sigma: float | Sequence[float] = 0.32, theta: float = 0.15, dt: float = 1.0
) -> ActionNoise:
    """The paper's exploration noise: an Ornstein-Uhlenbeck process, theta 0.15, sigma 0.32 (Section V).

    ``dt=1`` is the DDPG paper's discretisation ``x += theta (mu - x) + sigma N(0, 1)`` (ours: the
    paper gives no time step; SB3's default ``dt=1e-2`` would make the noise drift over hundreds
    of steps). In the policy's [-1, 1] action space; ``sigma`` may give one value per action channel (ours).
    """
    return OrnsteinUhlenbeckActionNoise(mean=np.zeros(action_dim), sigma=noise_sigma(sigma, action_dim), theta=theta, dt=dt)


class MPQTarget(NamedTuple):
    """What Algorithm 1 computes before it touches any network, for one minibatch."""

    features: th.Tensor  # [B, features]  the policy's features of s_l (the actor update reuses them)
    current_q: list[th.Tensor]  # m x [B]  Q_j(s_l, a_l), each with its own critic's graph
    eabe: th.Tensor  # [m]  EABE_j (Algorithm 1, eq. 20)
    critic_index: int  # c, the critic to train
    next_actions: th.Tensor  # [n, B, act]  mu_i(s_{l+1}) for every actor
    next_action_index: th.Tensor  # [B]  i*: the actor whose action is sub-greedy under Q_c (eq. 27-28)
    target: th.Tensor  # [B]  Y^c (eq. 29)


class MPQDPG(OffPolicyAlgorithm):
    """
    Multi Pseudo Q-learning based Deterministic Policy Gradient (MPQ-DPG).

    Paper: W. Shi, S. Song, C. Wu and C. L. P. Chen, "Multi Pseudo Q-Learning-Based Deterministic
    Policy Gradient for Tracking Control of Autonomous Underwater Vehicles", IEEE TNNLS.

    n actors and m critics, no target networks (Algorithm 1; ``target_tau`` adds them, ours). Every gradient step:
    the critic with the largest expected absolute Bellman error (EABE, eq. 20) is trained towards
    the Multi Pseudo Q-learning target (eq. 27-29): the next action is the sub-greedy action under
    that critic among the n actors' actions, valued by the average of the other m - 1 critics;
    then one actor drawn uniformly is trained by the deterministic policy gradient through that
    critic (eq. 25). Acting uses the mean of the actors (eq. 19) plus exploration noise.

    Defaults are the paper's (Appendix B and Section V) except where marked *ours*.

    :param policy: The policy model to use (``"MlpPolicy"``)
    :param env: The environment to learn from (if registered in Gym, can be str)
    :param learning_rate: learning rate of the critics' Adam (1e-3); a float or a schedule
        of the progress remaining (from 1 to 0)
    :param actor_learning_rate: learning rate of the actors' Adam (1e-4); float or schedule
    :param n_actors: n, the number of actors (>= 1)
    :param n_critics: m, the number of critics (>= 2: the MPQ target averages the others)
    :param critic_selection: ``"eabe"`` (train the critic of largest EABE, the paper's rule) or
        ``"random"`` (uniformly at random, the paper's ablation of Fig. 7)
    :param critic_weight_decay: L2 weight decay of the critics (1e-2)
    :param action_bounding: how an actor keeps its action in [-1, 1]: ``"tanh"`` (the paper's output
        layer, Fig. 3a) or ``"inverting-gradients"`` (*ours*, a lever against saturated actors: a
        linear output clipped where it acts, whose gradient is inverted at the bounds, Hausknecht and
        Stone 2016; see :class:`~sb3_mpqdpg.mpqdpg.policies.ActorNet`)
    :param actor_averaging: *ours*, off (None) by default: a rate tau in (0, 1] for an exponential moving
        average of every actor's weights, ``w_avg <- (1 - tau) w_avg + tau w`` after each gradient step,
        with which the deterministic policy acts (``predict(..., deterministic=True)``: evaluation and
        deployment); exploration and training use the live actors, so learning is unchanged (weight
        averaging against a policy that swings between updates: Nikishin et al. 2018, after SWA)
    :param target_tau: *ours*, off (None, the paper: no target networks) by default: a Polyak rate tau in
        (0, 1] for target copies of every actor and critic, ``w' <- (1 - tau) w' + tau w`` after each gradient
        step; the EABE bootstrap and the MPQ target (eq. 20, 27-29) then use the target actors' next actions
        and the target critics' values (as DDPG's targets, Lillicrap et al. 2016; SB3's DDPG and TD3 call it
        ``tau``, 0.005). The critics' own Q_j(s_l, a_l) and the actor update stay the live networks'
    :param preactivation_penalty: *ours*, off (None) by default: a weight lambda > 0 that adds
        ``lambda * mean(x^2)`` to the trained actor's loss (eq. 25), where x is its output layer's value
        before the bound (tanh's argument). A lever against saturated actors: where tanh saturates, the
        critic's gradient through it vanishes (tanh'(x) ~ 4 exp(-2|x|)) while this term's, ``2 lambda x``,
        grows with |x| and pulls the actor back inside; near the bounds' middle it is small
    :param buffer_size: size of the replay buffer (10 000)
    :param learning_starts: steps of uniformly random actions before learning starts
        (*ours*: 64, the smallest number that fills one minibatch; the paper is silent)
    :param batch_size: minibatch size N (64)
    :param gamma: the discount factor (0.99)
    :param train_freq: update the model every ``train_freq`` steps (1: every time step)
    :param gradient_steps: gradient steps after each rollout (1; -1: as many as env steps)
    :param action_noise: exploration noise; ``"ornstein-uhlenbeck"`` (default) builds the paper's
        OU process (theta 0.15, sigma 0.32, *ours*: dt = 1, see :func:`ornstein_uhlenbeck_noise`);
        an ``ActionNoise`` is used as given; ``None`` turns exploration noise off
    :param replay_buffer_class: Replay buffer class to use. If ``None``, it is selected automatically
    :param replay_buffer_kwargs: Keyword arguments of the replay buffer
    :param optimize_memory_usage: memory-efficient variant of the replay buffer
    :param n_steps: n-step returns through SB3's ``NStepReplayBuffer`` when > 1 (the paper: 1)
    :param flush_denormals: flush denormal floats to zero while ``learn`` runs (*ours*, on by
        default: with the critics' weight decay, weights decay into the denormal range and CPU
        training slows down up to ~10x over a run); the process-wide setting is restored afterwards
    :param stats_window_size: Window size for the rollout logging
    :param tensorboard_log: the log location for tensorboard (if None, no logging)
    :param policy_kwargs: additional arguments to be passed to the policy on creation
        (``net_arch``, ``activation_fn``, ``optimizer_class`` ...)
    :param verbose: Verbosity level: 0 no output, 1 info, 2 debug
    :param seed: Seed for the pseudo random generators
    :param device: Device (cpu, cuda, ...) on which the code should be run ("auto": CUDA if present)
    :param _init_setup_model: Whether or not to build the network at the creation of the instance
    """

    policy_aliases: ClassVar[dict[str, type[BasePolicy]]] = {"MlpPolicy": MlpPolicy}
    policy: MPQDPGPolicy
    actor: ActorEnsemble
    critic: CriticEnsemble

    def __init__(
        self,
        policy: str | type[MPQDPGPolicy],
        env: GymEnv | str,
        learning_rate: float | Schedule = 1e-3,
        actor_learning_rate: float | Schedule = 1e-4,
        n_actors: int = 2,
        n_critics: int = 2,
        critic_selection: str = "eabe",
        critic_weight_decay: float = 1e-2,
        action_bounding: str = "tanh",
        actor_averaging: float | None = None,
        target_tau: float | None = None,
        preactivation_penalty: float | None = None,
        buffer_size: int = 10_000,
        learning_starts: int = 64,
        batch_size: int = 64,
        gamma: float = 0.99,
        train_freq: int | tuple[int, str] = 1,
        gradient_steps: int = 1,
        action_noise: ActionNoise | str | None = "ornstein-uhlenbeck",
        replay_buffer_class: type[ReplayBuffer] | None = None,
        replay_buffer_kwargs: dict[str, Any] | None = None,
        optimize_memory_usage: bool = False,
        n_steps: int = 1,
        flush_denormals: bool = True,
        stats_window_size: int = 100,
        tensorboard_log: str | None = None,
        policy_kwargs: dict[str, Any] | None = None,
        verbose: int = 0,
        seed: int | None = None,
        device: th.device | str = "auto",
        _init_setup_model: bool = True,
    ):
        n_actors, n_critics = check_ensemble_sizes(n_actors, n_critics)
        check_action_bounding(action_bounding)
        check_actor_averaging(actor_averaging)
        check_target_tau(target_tau)
        check_preactivation_penalty(preactivation_penalty)
        for name, value in (("batch_size", batch_size), ("buffer_size", buffer_size)):
            if not is_count(value, 1):
                raise ValueError(f"{name} must be an integer >= 1, got {value!r}")
        if critic_selection not in CRITIC_SELECTIONS:
            raise ValueError(f"critic_selection must be one of {CRITIC_SELECTIONS}, got {critic_selection!r}")
        if isinstance(action_noise, str) and action_noise != "ornstein-uhlenbeck":
            raise ValueError(f"action_noise must be an ActionNoise, None or 'ornstein-uhlenbeck', got {action_noise!r}")
        super().__init__(
            policy,
            env,
            learning_rate,
            buffer_size,
            learning_starts,
            batch_size,
            0.0 if target_tau is None else float(target_tau),  # SB3's tau: 0, no target networks (the paper)
            gamma,
            train_freq,
            gradient_steps,
            action_noise=action_noise,  # type: ignore[arg-type]  (resolved in _setup_model)
            replay_buffer_class=replay_buffer_class,
            replay_buffer_kwargs=replay_buffer_kwargs,
            optimize_memory_usage=optimize_memory_usage,
            n_steps=n_steps,
            policy_kwargs=policy_kwargs,
            stats_window_size=stats_window_size,
            tensorboard_log=tensorboard_log,
            verbose=verbose,
            device=device,
            seed=seed,
            sde_support=False,
            supported_action_spaces=None,  # checked below, with a ValueError
            support_multi_env=True,
        )
        if self.env is not None and not isinstance(self.action_space, spaces.Box):
            raise ValueError(f"MPQDPG needs a continuous (Box) action space, got {self.action_space}")
        self.actor_learning_rate = actor_learning_rate
        self.n_actors = n_actors
        self.n_critics = n_critics
        self.critic_selection = critic_selection
        self.critic_weight_decay = critic_weight_decay
        self.action_bounding = action_bounding
        self.actor_averaging = actor_averaging
        self.target_tau = target_tau
        self.preactivation_penalty = preactivation_penalty
        self.flush_denormals = flush_denormals
        if _init_setup_model:
            self._setup_model()

    def _setup_model(self) -> None:
        self.actor_lr_schedule = FloatSchedule(self.actor_learning_rate)
        self.policy_kwargs = dict(self.policy_kwargs)  # never change the caller's dict
        self.policy_kwargs.update(
            n_actors=self.n_actors,
            n_critics=self.n_critics,
            actor_lr_schedule=self.actor_lr_schedule,
            critic_weight_decay=self.critic_weight_decay,
            action_bounding=self.action_bounding,
        )
        if self.actor_averaging is not None:  # absent (the paper's policy) unless asked for: old saves load as they were
            self.policy_kwargs["actor_averaging"] = self.actor_averaging
        if self.target_tau is not None:  # likewise: the paper has no target networks
            self.policy_kwargs["target_tau"] = self.target_tau
        super()._setup_model()
        self._create_aliases()
        if isinstance(self.action_noise, str):
            self.action_noise = ornstein_uhlenbeck_noise(int(np.prod(self.action_space.shape)))
        if not hasattr(self, "critic_selection_counts"):  # a loaded model keeps its own
            self.critic_selection_counts = np.zeros(self.n_critics, dtype=np.int64)
            # Algorithm 1: a = randint(1, n) before the first step
            self.last_actor_index = int(np.random.randint(self.n_actors))

    def _create_aliases(self) -> None:
        self.actor = self.policy.actor
        self.critic = self.policy.critic

    def mpq_target(self, replay_data: ReplayBufferSamples) -> MPQTarget:
        """EABE, the critic to train, the sub-greedy next actions and the MPQ target (Algorithm 1)."""
        obs = self.policy.features(replay_data.observations)
        next_obs = self.policy.features(replay_data.next_observations)
        rewards = replay_data.rewards.squeeze(1)  # [B]
        discounts = replay_data.discounts.squeeze(1) if replay_data.discounts is not None else self.gamma
        # terminal transitions drop the bootstrap; time-limit truncations keep it (SB3's timeout handling)
        bootstrap = (1.0 - replay_data.dones.squeeze(1)) * discounts  # [B]

        # Q_j(s_l, a_l) for every critic, each with its own graph: the trained critic's loss reuses its own
        current_q = [member(obs, replay_data.actions).squeeze(1) for member in self.critic.members]  # m x [B]
        actors, critics = self.policy.bootstrap_networks()  # the live ones (the paper), or targets (target_tau)
        with th.no_grad():
            next_actions = actors(next_obs)  # [n, B, act]: mu_i(s_{l+1}) for every actor
            next_q = critics(next_obs, next_actions)  # [m, n, B]: Q_j(s_{l+1}, mu_i(s_{l+1}))
            # EABE_j: each critic against its own bootstrap at the last-updated actor's action
            bellman = th.stack(current_q) - rewards - bootstrap * next_q[:, self.last_actor_index]  # [m, B]
            eabe = bellman.abs().mean(dim=1)  # [m]
            if self.critic_selection == "eabe":
                c = int(th.argmax(eabe).item())  # the worst critic is the one trained
            else:
                c = int(np.random.randint(self.n_critics))
            # sub-greedy next action under Q_c among the actors' actions, per sample (eq. 27-28)
            best = next_q[c].argmax(dim=0)  # [B]
            q_at_best = next_q.gather(1, best.view(1, 1, -1).expand(self.n_critics, 1, -1)).squeeze(1)  # [m, B]
            others = th.ones(self.n_critics, 1, device=q_at_best.device)
            others[c] = 0.0
            # MPQ target, eq. (29): the other m - 1 critics' average at the sub-greedy action
            target = rewards + bootstrap * (others * q_at_best).sum(dim=0) / (self.n_critics - 1)  # [B]
        return MPQTarget(obs, current_q, eabe, c, next_actions, best, target)

    def train(self, gradient_steps: int, batch_size: int = 64) -> None:
        self.policy.set_training_mode(True)
        progress = self._current_progress_remaining
        critic_lr, actor_lr = self.lr_schedule(progress), self.actor_lr_schedule(progress)
        for optimizer in self.policy.critic_optimizers:
            update_learning_rate(optimizer, critic_lr)
        for optimizer in self.policy.actor_optimizers:
            update_learning_rate(optimizer, actor_lr)
        self.logger.record("train/learning_rate", critic_lr)
        self.logger.record("train/actor_learning_rate", actor_lr)

        critic_losses, actor_losses, q_means, eabes, saturated, member_saturated = [], [], [], [], [], []
        penalties: list[float] = []
        for _ in range(gradient_steps):
            self._n_updates += 1
            replay_data = self.replay_buffer.sample(batch_size, env=self._vec_normalize_env)  # type: ignore[union-attr]
            mpq = self.mpq_target(replay_data)
            c = mpq.critic_index

            # update only critic c: L(omega_c) = mean_l (Q_c(s_l, a_l) - Y^c)^2, eq. (21)
            critic_loss = F.mse_loss(mpq.current_q[c], mpq.target)
            critic_optimizer = self.policy.critic_optimizers[c]
            critic_optimizer.zero_grad(set_to_none=True)
            critic_loss.backward()
            critic_optimizer.step()

            # draw a new actor uniformly and update only it, through Q_c (eq. 25)
            a = int(np.random.randint(self.n_actors))
            actor = self.actor.members[a]
            obs = mpq.features
            preactivation = actor.preactivation(obs)
            policy_actions = actor.bound(preactivation)
            actor_loss = -self.critic.members[c](obs, policy_actions).mean()
            if self.preactivation_penalty is not None:  # ours; the paper's loss without it
                penalty = preactivation.pow(2).mean()
                actor_loss = actor_loss + self.preactivation_penalty * penalty
                penalties.append(penalty.item())
            params = list(actor.parameters())
            if all(param.requires_grad for param in params):  # an actor held with requires_grad_(False) stays
                grads = th.autograd.grad(actor_loss, params)  # the critic's weight gradients are not needed
                for param, grad in zip(params, grads, strict=True):
                    param.grad = grad
                self.policy.actor_optimizers[a].step()
            self.policy.update_actor_average()  # ours, actor_averaging (none without it)
            self.policy.update_targets()  # ours, target_tau (none without it)
            self.last_actor_index = a

            self.critic_selection_counts[c] += 1
            critic_losses.append(critic_loss.item())
            actor_losses.append(actor_loss.item())
            q_means.append(mpq.current_q[c].mean().item())
            eabes.append(mpq.eabe.cpu().numpy())
            # tanh outputs at their bound have almost no gradient: a saturated actor comes back slowly if at all
            # (with inverting gradients the output may pass a bound by a little and is pushed back)
            saturated.append((policy_actions.detach().abs() > SATURATION_LEVEL).float().mean().item())
            # every actor's, on the next states the target already evaluated them at: an actor stuck at
            # its bounds drags the mean policy (eq. 19) with it while the others train
            member_saturated.append((mpq.next_actions.abs() > SATURATION_LEVEL).float().mean(dim=(1, 2)).cpu().numpy())

        eabe = np.mean(eabes, axis=0)
        self.logger.record("train/n_updates", self._n_updates)
        self.logger.record("train/critic_loss", np.mean(critic_losses))
        self.logger.record("train/actor_loss", np.mean(actor_losses))
        self.logger.record("train/q_mean", np.mean(q_means))
        self.logger.record("train/actor_saturation", np.mean(saturated))
        if penalties:  # the mean square pre-activation the penalty weighs
            self.logger.record("train/actor_preactivation_sq", np.mean(penalties))
        for i, value in enumerate(np.mean(member_saturated, axis=0)):
            self.logger.record(f"train/actor_{i}_saturation", float(value))
        self.logger.record("train/eabe_max", float(eabe.max()))
        self.logger.record("train/eabe_mean", float(eabe.mean()))
        self.logger.record("train/critic_index", c)
        self.logger.record("train/actor_index", self.last_actor_index)
        selected = self.critic_selection_counts / max(1, self.critic_selection_counts.sum())
        for j in range(self.n_critics):
            self.logger.record(f"train/eabe_{j}", float(eabe[j]))
            self.logger.record(f"train/critic_{j}_selected", float(selected[j]))

    def learn(
        self: SelfMPQDPG,
        total_timesteps: int = PAPER_TOTAL_TIMESTEPS,
        callback: MaybeCallback = None,
        log_interval: int = 4,
        tb_log_name: str = "MPQDPG",
        reset_num_timesteps: bool = True,
        progress_bar: bool = False,
    ) -> SelfMPQDPG:
        """Train; with no ``total_timesteps`` for the paper's budget of 1500 episodes x 1000 steps."""
        with flush_denormals(self.flush_denormals):
            return super().learn(
                total_timesteps=total_timesteps,
                callback=callback,
                log_interval=log_interval,
                tb_log_name=tb_log_name,
                reset_num_timesteps=reset_num_timesteps,
                progress_bar=progress_bar,
            )

    @classmethod
    def load(cls, path, env=None, device="auto", custom_objects=None, print_system_info=False, force_reset=True, **kwargs):  # type: ignore[override]
        """SB3's ``load``, after checking that ``path`` was saved by MPQ-DPG (a ``ValueError`` naming the
        policy class that saved it otherwise: load a DDPG or TD3 zip with ``DDPG.load`` / ``TD3.load``)."""
        saved_by = _not_saved_by_mpqdpg(path)
        if saved_by is not None:
            raise ValueError(f"{path} was not saved by MPQDPG: its policy class comes from {saved_by!r} "
                             f"(load it with that algorithm's class, e.g. stable_baselines3.DDPG.load)")  # fmt: skip
        return super().load(path, env=env, device=device, custom_objects=custom_objects,
                            print_system_info=print_system_info, force_reset=force_reset, **kwargs)  # fmt: skip

    def _excluded_save_params(self) -> list[str]:
        return super()._excluded_save_params() + ["actor", "critic", "actor_lr_schedule"]  # noqa: RUF005

    def _get_torch_save_params(self) -> tuple[list[str], list[str]]:
        optimizers = [f"policy.actor_optimizer_{i}" for i in range(self.n_actors)]
        optimizers += [f"policy.critic_optimizer_{j}" for j in range(self.n_critics)]
        return ["policy", *optimizers], []


def _not_saved_by_mpqdpg(path) -> str | None:
    """The policy class's module of a saved SB3 zip that lacks MPQ-DPG's ``n_actors`` (None where it has it,
    or where the zip cannot be read so: SB3's own ``load`` reports that)."""
    import json
    import zipfile

    if isinstance(path, (str, os.PathLike)) and not str(path).endswith(".zip") and os.path.exists(f"{path}.zip"):
        path = f"{path}.zip"
    try:
        with zipfile.ZipFile(path) as archive:
            data = json.loads(archive.read("data"))
    except (OSError, KeyError, TypeError, ValueError, zipfile.BadZipFile):
        return None
    if "n_actors" in data:
        return None
    return str(data.get("policy_class", {}).get("__module__", "an unknown policy class"))

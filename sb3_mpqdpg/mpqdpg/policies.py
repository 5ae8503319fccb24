"""Policies for MPQ-DPG: n actors and m critics, each its own network, evaluated as one batch.

Each member (one actor or one critic) owns its ``nn.Parameter``s, so it has its own optimizer
state and its own names in the state dict. The members' parameters of one layer are *views*
of one stacked tensor ``[E, out, in]``: an optimizer step on a member writes straight into the
stack, so the whole ensemble can be evaluated with batched matrix products and no copy
(an ensemble is a tensor dimension, as in CORL's ``VectorizedLinear``). The batched path is for
evaluation only (no gradient reaches the members through it); gradients go through the
members' own forward passes.
"""

from __future__ import annotations

import itertools
import math
from typing import Any

import torch as th
from gymnasium import spaces
from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.preprocessing import get_action_dim
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor, FlattenExtractor
from stable_baselines3.common.type_aliases import PyTorchObs, Schedule
from torch import nn
from torch.nn import functional as F

from sb3_mpqdpg.common.validation import is_count, is_finite_number, is_number

#: Appendix B: final-layer weights and biases drawn from U(-3e-3, 3e-3).
FINAL_LAYER_INIT = 3e-3

#: How an actor keeps its action in [-1, 1]: the paper's tanh output (Fig. 3a), or (ours, a lever
#: measured beside the paper's setting) a linear output bounded by inverting gradients.
ACTION_BOUNDINGS = ("tanh", "inverting-gradients")


class _InvertGradients(th.autograd.Function):
    """Identity forward; backward scales the gradient of each action component by the room left
    towards the bound the descent step moves it to (Hausknecht and Stone, "Deep Reinforcement
    Learning in Parameterized Action Space", ICLR 2016, "inverting gradients"; bounds [-1, 1]):
    ``g * (1 - p) / 2`` where the step increases p (``g < 0``), ``g * (p + 1) / 2`` where it
    decreases it. Past a bound the factor turns negative and the step points back inside.

    Unlike a tanh output, whose gradient vanishes where it saturates, an actor at its bound keeps a
    gradient that can move it away from the bound.
    """

    @staticmethod
    def forward(ctx, p: th.Tensor) -> th.Tensor:
        ctx.save_for_backward(p)
        return p.view_as(p)

    @staticmethod
    def backward(ctx, grad: th.Tensor) -> th.Tensor:
        (p,) = ctx.saved_tensors
        return grad * th.where(grad < 0, 1.0 - p, p + 1.0) / 2.0


def invert_gradients(p: th.Tensor) -> th.Tensor:
    """``p`` unchanged, with its gradient inverted at the bounds [-1, 1] (:class:`_InvertGradients`)."""
    return _InvertGradients.apply(p)


def check_action_bounding(action_bounding: Any) -> str:
    """``action_bounding`` if it is one of :data:`ACTION_BOUNDINGS`, else a ValueError naming it."""
    if action_bounding not in ACTION_BOUNDINGS:
        raise ValueError(f"action_bounding must be one of {ACTION_BOUNDINGS}, got {action_bounding!r}")
    return action_bounding


def check_rate(name: str, value: Any) -> float | None:
    """``value`` as a float if it is None (off) or a rate in (0, 1], else a ValueError naming ``name``."""
    if value is None:
        return None
    if not (is_number(value) and 0 < value <= 1):
        raise ValueError(f"{name} must be None (off) or a rate in (0, 1], got {value!r}")
    return float(value)


def check_actor_averaging(actor_averaging: Any) -> float | None:
    return check_rate("actor_averaging", actor_averaging)


def check_target_tau(target_tau: Any) -> float | None:
    return check_rate("target_tau", target_tau)


def check_preactivation_penalty(preactivation_penalty: Any) -> float | None:
    """``preactivation_penalty`` as a float if it is None (off) or a finite weight > 0, else a ValueError naming it."""
    if preactivation_penalty is None:
        return None
    if not (is_finite_number(preactivation_penalty) and preactivation_penalty > 0):
        raise ValueError(f"preactivation_penalty must be None (off) or a finite weight > 0, got {preactivation_penalty!r}")
    return float(preactivation_penalty)


def check_ensemble_sizes(n_actors: Any, n_critics: Any) -> tuple[int, int]:
    """``n_actors >= 1`` and ``n_critics >= 2`` (the MPQ target averages the other critics), as ints."""
    if not is_count(n_actors, 1):
        raise ValueError(f"n_actors must be an integer >= 1, got {n_actors!r}")
    if not is_count(n_critics, 2):
        raise ValueError(f"n_critics must be an integer >= 2 (the MPQ target averages the other critics), got {n_critics!r}")
    return int(n_actors), int(n_critics)


def _paper_init(layers: nn.ModuleList) -> None:
    """Appendix B initialisation: U(+-1/sqrt(fan_in)) for hidden layers, U(+-3e-3) for the last."""
    for i, layer in enumerate(layers):
        bound = FINAL_LAYER_INIT if i == len(layers) - 1 else 1.0 / math.sqrt(layer.in_features)
        nn.init.uniform_(layer.weight, -bound, bound)
        nn.init.uniform_(layer.bias, -bound, bound)


class ActorNet(nn.Module):
    """One deterministic actor mu_theta_i(s): hidden layers with ``activation_fn``, tanh output (Fig. 3a).

    With ``action_bounding="inverting-gradients"`` (ours) the output is linear and its gradient is
    inverted at the bounds (:func:`invert_gradients`); ``forward`` then returns the unclipped output
    (the actor update differentiates through it), while the ensemble's batched ``forward``, which acts
    and builds the targets, clips it to [-1, 1].
    """

    def __init__(
        self,
        features_dim: int,
        action_dim: int,
        net_arch: list[int],
        activation_fn: type[nn.Module],
        action_bounding: str = "tanh",
    ):
        super().__init__()
        sizes = [features_dim, *net_arch, action_dim]
        self.layers = nn.ModuleList(nn.Linear(i, o) for i, o in itertools.pairwise(sizes))
        self.activation = activation_fn()
        self.action_bounding = check_action_bounding(action_bounding)
        _paper_init(self.layers)

    def preactivation(self, features: th.Tensor) -> th.Tensor:
        """The output layer's value before the bound (tanh's argument, or the linear output)."""
        x = features
        for layer in self.layers[:-1]:
            x = self.activation(layer(x))
        return self.layers[-1](x)

    def bound(self, x: th.Tensor) -> th.Tensor:
        """The action from a :meth:`preactivation`: tanh, or inverting gradients (unclipped)."""
        return th.tanh(x) if self.action_bounding == "tanh" else invert_gradients(x)

    def forward(self, features: th.Tensor) -> th.Tensor:
        return self.bound(self.preactivation(features))


class CriticNet(nn.Module):
    """One critic Q_omega_j(s, a): the action enters at the second linear layer (Fig. 3b, Appendix B).

    The second layer's weight is ``[W_h | W_a]``; it is applied as ``W_h h1 + W_a a + b`` so that
    a gradient with respect to the action never pays for the ``W_h h1`` product. With ``layer_norm`` (ours)
    every hidden layer's pre-activation is layer-normalised, with a learned gain and bias (``norms``).
    """

    def __init__(self, features_dim: int, action_dim: int, net_arch: list[int], activation_fn: type[nn.Module],
                 layer_norm: bool = False):  # fmt: skip
        super().__init__()
        sizes = [features_dim, *net_arch, 1]
        in_sizes = list(sizes[:-1])
        in_sizes[1] += action_dim
        self.layers = nn.ModuleList(nn.Linear(i, o) for i, o in zip(in_sizes, sizes[1:], strict=True))
        self.norms = nn.ModuleList(nn.LayerNorm(size) for size in net_arch) if layer_norm else None
        self.activation = activation_fn()
        self.hidden_dim = sizes[1]
        _paper_init(self.layers)

    def _hidden(self, i: int, z: th.Tensor) -> th.Tensor:
        return self.activation(z if self.norms is None else self.norms[i](z))

    def forward(self, features: th.Tensor, actions: th.Tensor) -> th.Tensor:
        h = self._hidden(0, self.layers[0](features))
        w = self.layers[1].weight
        z = F.linear(h, w[:, : self.hidden_dim], self.layers[1].bias) + F.linear(actions, w[:, self.hidden_dim :])
        for i, layer in enumerate(self.layers[2:], start=1):
            z = layer(self._hidden(i, z))
        return z


class _Ensemble(nn.Module):
    """E members of one architecture whose parameters are views of stacked ``[E, ...]`` tensors."""

    def __init__(self, members: list[nn.Module]):
        super().__init__()
        self.members = nn.ModuleList(members)
        self.activation = members[0].activation
        self._bind()

    def __len__(self) -> int:
        return len(self.members)

    def _bind(self) -> None:
        """(Re)allocate the stacks and point every member's parameters into them."""
        per_member = [list(member.parameters()) for member in self.members]
        self._stacked: list[th.Tensor] = []
        for params in zip(*per_member, strict=True):
            stacked = th.stack([p.detach() for p in params])
            for e, p in enumerate(params):
                p.data = stacked[e]
            self._stacked.append(stacked)
        self._params = [p for params in per_member for p in params]
        self._ptrs = [p.data_ptr() for p in self._params]

    def _apply(self, fn, recurse=True):  # .to(), .cuda(), .double() ... re-allocate the parameters
        super()._apply(fn, recurse)
        self._bind()
        return self

    def _act(self, x: th.Tensor) -> th.Tensor:
        """The hidden activation, in place where it is ReLU (the batched path keeps no graph)."""
        return x.relu_() if isinstance(self.activation, nn.ReLU) else self.activation(x)

    def stacked(self) -> list[th.Tensor]:
        """The stacked parameters ``[weight_0, bias_0, weight_1, ...]``, each ``[E, ...]`` (no gradient)."""
        if any(p.data_ptr() != ptr for p, ptr in zip(self._params, self._ptrs, strict=True)):
            self._bind()  # a member's storage was replaced (deepcopy, load_state_dict(assign=True) ...)
        return self._stacked


class ActorEnsemble(_Ensemble):
    """The n actors of eq. (19); ``forward`` evaluates all of them at once."""

    def forward(self, features: th.Tensor) -> th.Tensor:
        """All actors' actions ``[n, B, action_dim]`` in [-1, 1] for features ``[B, features_dim]``
        (no gradient): tanh outputs, or linear outputs clipped to the bounds (``inverting-gradients``)."""
        ws = self.stacked()
        x = features.unsqueeze(0).expand(len(self), *features.shape)  # [n, B, in]
        n_layers = len(ws) // 2
        for i in range(n_layers - 1):
            x = self._act(th.baddbmm(ws[2 * i + 1].unsqueeze(1), x, ws[2 * i].transpose(1, 2)))
        x = th.baddbmm(ws[-1].unsqueeze(1), x, ws[-2].transpose(1, 2))
        return x.tanh_() if self.members[0].action_bounding == "tanh" else x.clamp_(-1.0, 1.0)


class CriticEnsemble(_Ensemble):
    """The m critics; ``forward`` evaluates all of them at once, on one action or on many."""

    def forward(self, features: th.Tensor, actions: th.Tensor) -> th.Tensor:
        """Q values of every critic (no gradient).

        :param features: ``[B, features_dim]``
        :param actions: ``[B, action_dim]`` (one action per sample) or ``[n, B, action_dim]``
            (n candidate actions per sample, e.g. every actor's)
        :return: ``[m, B]`` or ``[m, n, B]``. The expensive ``W_h h1`` product is computed once per
            critic and shared by all n candidates: the action only enters through ``W_a a``.
        """
        stacked = self.stacked()
        m = len(self)
        n_linear = 2 * len(self.members[0].layers)
        ws, norms = stacked[:n_linear], stacked[n_linear:]  # linear layers' [w, b, ...]; layer norms' [gain, bias, ...]

        def hidden(i: int, z: th.Tensor) -> th.Tensor:  # layer i's activation (after its layer norm)
            if norms:
                z = F.layer_norm(z, z.shape[-1:], eps=self.members[0].norms[i].eps)
                z = th.addcmul(norms[2 * i + 1].unsqueeze(1), z, norms[2 * i].unsqueeze(1))
            return self._act(z)

        hidden_dim = self.members[0].hidden_dim
        x = features.unsqueeze(0).expand(m, *features.shape)  # [m, B, in]
        h = hidden(0, th.baddbmm(ws[1].unsqueeze(1), x, ws[0].transpose(1, 2)))  # [m, B, h1]
        w_h, w_a = ws[2][:, :, :hidden_dim], ws[2][:, :, hidden_dim:]
        z = th.baddbmm(ws[3].unsqueeze(1), h, w_h.transpose(1, 2))  # [m, B, h2]: W_h h1 + b, once per critic
        if actions.dim() == 2:
            lead = (m, actions.shape[0])
            a = actions.unsqueeze(0).expand(m, *actions.shape)  # [m, B, act]
        else:
            n, batch = actions.shape[0], actions.shape[1]
            lead = (m, n, batch)
            z = z.unsqueeze(1).expand(m, n, batch, z.shape[-1]).reshape(m, n * batch, z.shape[-1])  # [m, n*B, h2]
            a = actions.reshape(1, n * batch, -1).expand(m, n * batch, actions.shape[-1])  # [m, n*B, act]
        z = z.baddbmm_(a, w_a.transpose(1, 2))  # + W_a a
        for i in range(2, len(ws) // 2):
            z = th.baddbmm(ws[2 * i + 1].unsqueeze(1), hidden(i - 1, z), ws[2 * i].transpose(1, 2))
        return z.reshape(lead)


class MPQDPGPolicy(BasePolicy):
    """Hybrid actors-critics policy of MPQ-DPG (Section IV-A): n actors, m critics, no target networks
    (unless ``target_tau``, ours).

    Acting uses the average policy of eq. (19), ``mu_f(s) = (1/n) sum_i mu_theta_i(s)``.
    Every actor and every critic has its own optimizer (``actor_optimizers[i]``,
    ``critic_optimizers[j]``), so that training one member leaves the others untouched.

    :param observation_space: Observation space (flat Box)
    :param action_space: Action space (Box)
    :param lr_schedule: learning-rate schedule of the critics
    :param net_arch: hidden layers, shared by actors and critics (``[400, 300]`` by default,
        Appendix B) or ``dict(pi=[...], qf=[...])``
    :param activation_fn: activation of the hidden layers (ReLU, Appendix B)
    :param n_actors: n, the number of actors (>= 1)
    :param n_critics: m, the number of critics (>= 2)
    :param actor_lr_schedule: learning-rate schedule of the actors (``lr_schedule`` if None)
    :param critic_weight_decay: L2 weight decay of the critics' optimizers (1e-2, Appendix B)
    :param action_bounding: ``"tanh"`` (the paper's actor output, Fig. 3a) or ``"inverting-gradients"``
        (ours: a linear output whose gradient is inverted at the bounds, see :class:`ActorNet`)
    :param features_extractor_class: features extractor shared by all members (no parameters
        by default)
    :param features_extractor_kwargs: its keyword arguments
    :param normalize_images: whether to divide image observations by 255
    :param optimizer_class: optimizer of every member (Adam, Appendix B)
    :param actor_averaging: *ours*, None (the paper) or a rate tau in (0, 1]: keep an exponential moving
        average of every actor's weights (updated after each gradient step) and act with it when
        ``deterministic=True`` (evaluation), with the live actors otherwise (exploration)
    :param optimizer_kwargs: extra keyword arguments of every member's optimizer (with Adam,
        ``{"fused": True}`` by default: the same algorithm, a faster kernel)
    :param target_tau: *ours*, None (the paper: no target networks) or a Polyak rate tau in (0, 1]: keep target
        copies of every actor and critic (``actor_target``, ``critic_target``), moved towards them by
        :meth:`update_targets` after each gradient step, from which the algorithm computes its bootstrap values
    :param critic_layer_norm: *ours*, False (the paper) or True: layer normalisation of every hidden
        pre-activation of the critics, its gains and biases outside ``critic_weight_decay``
    """

    actor: ActorEnsemble
    critic: CriticEnsemble

    def __init__(
        self,
        observation_space: spaces.Space,
        action_space: spaces.Box,
        lr_schedule: Schedule,
        net_arch: list[int] | dict[str, list[int]] | None = None,
        activation_fn: type[nn.Module] = nn.ReLU,
        n_actors: int = 2,
        n_critics: int = 2,
        actor_lr_schedule: Schedule | None = None,
        critic_weight_decay: float = 1e-2,
        action_bounding: str = "tanh",
        features_extractor_class: type[BaseFeaturesExtractor] = FlattenExtractor,
        features_extractor_kwargs: dict[str, Any] | None = None,
        normalize_images: bool = True,
        optimizer_class: type[th.optim.Optimizer] = th.optim.Adam,
        optimizer_kwargs: dict[str, Any] | None = None,
        actor_averaging: float | None = None,
        target_tau: float | None = None,
        critic_layer_norm: bool = False,
    ):
        super().__init__(
            observation_space,
            action_space,
            features_extractor_class,
            features_extractor_kwargs,
            optimizer_class=optimizer_class,
            optimizer_kwargs=optimizer_kwargs,
            squash_output=True,
            normalize_images=normalize_images,
        )
        n_actors, n_critics = check_ensemble_sizes(n_actors, n_critics)
        if not (critic_weight_decay >= 0):
            raise ValueError(f"critic_weight_decay must be >= 0, got {critic_weight_decay!r}")
        if optimizer_kwargs is None and optimizer_class is th.optim.Adam:
            # ours: the fused Adam kernel (same algorithm) is ~2.5x faster per step on CPU
            self.optimizer_kwargs = {"fused": True}
        if net_arch is None:
            net_arch = [400, 300]
        if isinstance(net_arch, dict):
            actor_arch, critic_arch = list(net_arch["pi"]), list(net_arch["qf"])
        else:
            actor_arch = critic_arch = list(net_arch)
        if len(critic_arch) < 1:
            raise ValueError("net_arch of the critics needs at least one hidden layer (the action enters the second layer)")
        self.net_arch = net_arch
        self.activation_fn = activation_fn
        self.n_actors = n_actors
        self.n_critics = n_critics
        self.critic_weight_decay = critic_weight_decay
        self.action_bounding = check_action_bounding(action_bounding)
        self.actor_lr_schedule = actor_lr_schedule
        self.actor_averaging = check_actor_averaging(actor_averaging)
        self.target_tau = check_target_tau(target_tau)
        if not isinstance(critic_layer_norm, bool):
            raise ValueError(f"critic_layer_norm must be True or False, got {critic_layer_norm!r}")
        self.critic_layer_norm = critic_layer_norm
        self._build(lr_schedule, actor_lr_schedule or lr_schedule, actor_arch, critic_arch)

    def _build(
        self, lr_schedule: Schedule, actor_lr_schedule: Schedule, actor_arch: list[int], critic_arch: list[int]
    ) -> None:
        self.features_extractor = self.make_features_extractor()
        features_dim = self.features_extractor.features_dim
        action_dim = get_action_dim(self.action_space)

        def actors() -> ActorEnsemble:
            return ActorEnsemble(
                [ActorNet(features_dim, action_dim, actor_arch, self.activation_fn, self.action_bounding)
                 for _ in range(self.n_actors)]
            )  # fmt: skip

        def critics() -> CriticEnsemble:
            return CriticEnsemble(
                [
                    CriticNet(features_dim, action_dim, critic_arch, self.activation_fn, self.critic_layer_norm)
                    for _ in range(self.n_critics)
                ]
            )

        def frozen_copy(copy: _Ensemble, of: _Ensemble) -> _Ensemble:
            copy.load_state_dict(of.state_dict())
            return copy.requires_grad_(False)

        self.actor = actors()
        self.critic = critics()
        # ours (actor_averaging): an exponential moving average of every actor's weights, which the
        # deterministic policy uses; it is not trained and never feeds back into training
        self.actor_average = None
        if self.actor_averaging is not None:
            self.actor_average = frozen_copy(actors(), self.actor)
        # ours (target_tau): target networks, Polyak averages of every member, for the bootstrap values only
        self.actor_target = self.critic_target = None
        if self.target_tau is not None:
            self.actor_target = frozen_copy(actors(), self.actor)
            self.critic_target = frozen_copy(critics(), self.critic)
        self._mode_dependent = [m for m in self.modules() if m is not self and type(m) not in _MODE_FREE]
        # One optimizer per member; attribute names contain "optim" for SB3's save/load.
        self.actor_optimizers = []
        for i, member in enumerate(self.actor.members):
            optimizer = self.optimizer_class(member.parameters(), lr=actor_lr_schedule(1), **self.optimizer_kwargs)
            setattr(self, f"actor_optimizer_{i}", optimizer)
            self.actor_optimizers.append(optimizer)
        self.critic_optimizers = []
        critic_kwargs = {"weight_decay": self.critic_weight_decay, **self.optimizer_kwargs}
        for j, member in enumerate(self.critic.members):
            groups = [{"params": list(member.layers.parameters())}]
            if member.norms is not None:  # the paper's L2 is on the critics' weights; layer norms' gains stay out
                groups.append({"params": list(member.norms.parameters()), "weight_decay": 0.0})
            optimizer = self.optimizer_class(groups, lr=lr_schedule(1), **critic_kwargs)
            setattr(self, f"critic_optimizer_{j}", optimizer)
            self.critic_optimizers.append(optimizer)

    def _get_constructor_parameters(self) -> dict[str, Any]:
        data = super()._get_constructor_parameters()
        data.update(
            dict(
                net_arch=self.net_arch,
                activation_fn=self.activation_fn,
                n_actors=self.n_actors,
                n_critics=self.n_critics,
                actor_lr_schedule=None,  # schedules are not saved with a policy (as lr_schedule)
                critic_weight_decay=self.critic_weight_decay,
                action_bounding=self.action_bounding,
                lr_schedule=self._dummy_schedule,
                features_extractor_class=self.features_extractor_class,
                features_extractor_kwargs=self.features_extractor_kwargs,
                normalize_images=self.normalize_images,
                optimizer_class=self.optimizer_class,
                optimizer_kwargs=self.optimizer_kwargs,
                actor_averaging=self.actor_averaging,
                target_tau=self.target_tau,
                critic_layer_norm=self.critic_layer_norm,
            )
        )
        return data

    def set_training_mode(self, mode: bool) -> None:
        """Put the modules whose behaviour depends on the mode (dropout, batch norm ...) in train or eval mode.

        SB3 switches the mode at every rollout step and every ``train`` call; walking all
        ``2 (n + m)`` member modules each time costs more than a forward pass of a small net, so
        only the modules of :attr:`_mode_dependent` are switched (none, with the default members).
        """
        self.training = mode
        for module in self._mode_dependent:
            module.train(mode)

    def features(self, obs: PyTorchObs) -> th.Tensor:
        """Observations to the features every member reads (preprocessing + shared extractor)."""
        return self.extract_features(obs, self.features_extractor)

    def forward(self, obs: PyTorchObs, deterministic: bool = True) -> th.Tensor:
        return self._predict(obs, deterministic=deterministic)

    def _predict(self, observation: PyTorchObs, deterministic: bool = True) -> th.Tensor:
        # eq. (19): the average of the n actors (exploration noise is added by the algorithm); with
        # actor_averaging (ours) the deterministic policy is that of the actors' weight averages
        actors = self.actor_average if deterministic and self.actor_average is not None else self.actor
        return actors(self.features(observation)).mean(dim=0)

    @th.no_grad()
    def update_actor_average(self) -> None:
        """One step of the weight average (``actor_averaging`` = tau): ``w_avg <- (1 - tau) w_avg + tau w``."""
        if self.actor_average is None:
            return
        for average, weights in zip(self.actor_average.stacked(), self.actor.stacked(), strict=True):
            average.lerp_(weights, self.actor_averaging)

    @th.no_grad()
    def update_targets(self) -> None:
        """One Polyak step of the target networks (``target_tau`` = tau): ``w' <- (1 - tau) w' + tau w``."""
        if self.actor_target is None or self.critic_target is None:
            return
        for target, live in ((self.actor_target, self.actor), (self.critic_target, self.critic)):
            for target_weights, weights in zip(target.stacked(), live.stacked(), strict=True):
                target_weights.lerp_(weights, self.target_tau)

    def bootstrap_networks(self) -> tuple[ActorEnsemble, CriticEnsemble]:
        """The actors and critics the bootstrap values come from: the target networks with ``target_tau``,
        the live ones otherwise (the paper)."""
        if self.actor_target is None or self.critic_target is None:
            return self.actor, self.critic
        return self.actor_target, self.critic_target


#: Module types whose forward pass does not depend on train/eval mode.
_MODE_FREE = (
    nn.Linear, nn.LayerNorm, nn.ModuleList, nn.Flatten, nn.Identity, nn.ReLU, nn.Tanh, nn.ELU, nn.LeakyReLU, nn.SiLU, nn.GELU,
    ActorNet, CriticNet, ActorEnsemble, CriticEnsemble, FlattenExtractor,
)  # fmt: skip

MlpPolicy = MPQDPGPolicy

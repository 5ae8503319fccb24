"""MPQDPG: Algorithm 1 checked against an independent computation, and SB3 behaviour."""

import math

import gymnasium as gym
import numpy as np
import pytest
import torch as th
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.noise import NormalActionNoise, OrnsteinUhlenbeckActionNoise
from stable_baselines3.common.type_aliases import ReplayBufferSamples

import sb3_mpqdpg  # noqa: F401
from sb3_mpqdpg import MPQDPG

TINY = dict(net_arch=[5, 4])


def make(env="RemusTracking-RT1-v0", n=3, m=3, **kwargs):
    kwargs.setdefault("policy_kwargs", TINY)
    kwargs.setdefault("learning_starts", 20)
    kwargs.setdefault("device", "cpu")
    return MPQDPG("MlpPolicy", env, n_actors=n, n_critics=m, **kwargs)


# ---------------------------------------------------------------- an independent Algorithm 1
def np_layers(member):
    return [(layer.weight.detach().double().numpy(), layer.bias.detach().double().numpy()) for layer in member.layers]


def np_actor(layers, s):
    x = s
    for w, b in layers[:-1]:
        x = np.maximum(w @ x + b, 0.0)
    w, b = layers[-1]
    return np.tanh(w @ x + b)


def np_critic(layers, s, a):
    (w1, b1), (w2, b2), (w3, b3) = layers
    h1 = np.maximum(w1 @ s + b1, 0.0)
    h2 = np.maximum(w2 @ np.concatenate([h1, a]) + b2, 0.0)  # the action joins at the second layer
    return float((w3 @ h2 + b3)[0])


def independent_mpq(model, data, gamma_l, targets=False):
    """Algorithm 1 in numpy; ``targets``: the bootstrap values from the target networks (``target_tau``, ours)."""
    live_critics = [np_layers(c) for c in model.critic.members]
    actor_source = model.policy.actor_target if targets else model.actor
    critic_source = model.policy.critic_target if targets else model.critic
    actors = [np_layers(a) for a in actor_source.members]
    critics = [np_layers(c) for c in critic_source.members]
    n, m = len(actors), len(critics)
    s, a, s1 = (t.double().numpy() for t in (data.observations, data.actions, data.next_observations))
    r, d = data.rewards.double().numpy()[:, 0], data.dones.double().numpy()[:, 0]
    B = len(r)
    q = np.array([[np_critic(live_critics[j], s[k], a[k]) for k in range(B)] for j in range(m)])
    next_a = [[np_actor(actors[i], s1[k]) for k in range(B)] for i in range(n)]
    next_q = np.array([[[np_critic(critics[j], s1[k], next_a[i][k]) for k in range(B)] for i in range(n)] for j in range(m)])
    prev = model.last_actor_index
    eabe = np.array(
        [np.mean([abs(q[j, k] - r[k] - gamma_l[k] * (1 - d[k]) * next_q[j, prev, k]) for k in range(B)]) for j in range(m)]
    )
    c = int(np.argmax(eabe))
    best = np.array([int(np.argmax(next_q[c, :, k])) for k in range(B)])
    target = np.array(
        [r[k] + gamma_l[k] * (1 - d[k]) / (m - 1) * sum(next_q[j, best[k], k] for j in range(m) if j != c) for k in range(B)]
    )
    return q, eabe, c, best, target


def fixed_batch(rng, B=9, with_discounts=False):
    def t(x):
        return th.tensor(x, dtype=th.float32)

    return ReplayBufferSamples(
        observations=t(rng.uniform(-1, 1, (B, 10))),
        actions=t(rng.uniform(-1, 1, (B, 2))),
        next_observations=t(rng.uniform(-1, 1, (B, 10))),
        dones=t((rng.uniform(size=(B, 1)) < 0.3).astype(np.float32)),
        rewards=t(rng.normal(size=(B, 1))),
        discounts=t(0.99 ** rng.integers(1, 4, (B, 1))) if with_discounts else None,
    )


def set_fixed_weights(model, seed):
    rng = np.random.default_rng(seed)
    with th.no_grad():
        for p in model.policy.parameters():
            p.copy_(th.tensor(rng.normal(0, 1.0, p.shape), dtype=th.float32))


@pytest.mark.parametrize("with_discounts", [False, True])
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_mpq_target_matches_an_independent_computation(seed, with_discounts):
    model = make(n=3, m=4, seed=seed)
    set_fixed_weights(model, seed)
    rng = np.random.default_rng(100 + seed)
    data = fixed_batch(rng, with_discounts=with_discounts)
    gamma_l = data.discounts.double().numpy()[:, 0] if with_discounts else np.full(len(data.rewards), 0.99)
    for prev in range(3):
        model.last_actor_index = prev
        q, eabe, c, best, target = independent_mpq(model, data, gamma_l)
        got = model.mpq_target(data)
        np.testing.assert_allclose(th.stack(got.current_q).detach().numpy(), q, rtol=1e-5, atol=1e-5)
        np.testing.assert_allclose(got.eabe.numpy(), eabe, rtol=1e-5, atol=1e-5)
        assert got.critic_index == c
        np.testing.assert_array_equal(got.next_action_index.numpy(), best)
        np.testing.assert_allclose(got.target.numpy(), target, rtol=1e-5, atol=1e-5)
    assert len(set(best)) > 1  # the batch exercises the per-sample argmax over the actors, not one actor for all


def test_eabe_picks_the_critic_with_the_largest_error():
    model = make(n=2, m=3, seed=0)
    set_fixed_weights(model, 5)
    data = fixed_batch(np.random.default_rng(0))
    with th.no_grad():  # make critic 1 far worse than the others: a large output bias
        model.critic.members[1].layers[-1].bias.add_(1e3)
    assert model.mpq_target(data).critic_index == 1


# ---------------------------------------------------------------- one step, one critic, one actor
def snapshot(model):
    return {name: p.detach().clone() for name, p in model.policy.named_parameters()}


def changed_members(before, after, kind):
    changed = set()
    for name, p in after.items():
        if name.startswith(f"{kind}.members.") and not th.equal(before[name], p):
            changed.add(int(name.split(".")[2]))
    return changed


def one_step(model, batch_size):
    """One gradient step, checked to train exactly the critic it counts and the actor it names; the parameters
    before and after it and that critic's index."""
    before = snapshot(model)
    counts = model.critic_selection_counts.copy()
    model.train(gradient_steps=1, batch_size=batch_size)
    after = snapshot(model)
    (c,) = np.flatnonzero(model.critic_selection_counts - counts)
    assert changed_members(before, after, "critic") == {c}
    assert changed_members(before, after, "actor") == {model.last_actor_index}
    return before, after, c


@pytest.mark.parametrize(("selection", "layer_norm"), [("eabe", False), ("random", False), ("eabe", True)])
def test_one_gradient_step_changes_exactly_one_critic_and_one_actor(selection, layer_norm):
    model = make(n=3, m=4, seed=1, critic_selection=selection, policy_kwargs={**TINY, "critic_layer_norm": layer_norm})
    model.learn(300)  # every member has Adam moments and weight decay by now
    for _ in range(5):
        before, after, c = one_step(model, batch_size=32)
        for name in after:  # every parameter of the trained members moved
            if name.startswith(f"critic.members.{c}.") or name.startswith(f"actor.members.{model.last_actor_index}."):
                assert not th.equal(before[name], after[name]), name


def test_the_actor_step_goes_through_the_chosen_critic_eq_25():
    """One gradient step: the drawn actor moves by Adam's first step on grad -mean Q_c(s, mu_a(s)), c the critic
    EABE chose (after its own update, which comes first); through another critic it would move otherwise."""
    import copy

    fresh = make(n=3, m=3, seed=2, learning_starts=1000)
    fresh.learn(64)  # the buffer filled, no gradient step yet: the next is every member's first
    actors_before = copy.deepcopy(fresh.actor.members)
    counts = fresh.critic_selection_counts.copy()
    state = np.random.get_state()
    fresh.train(gradient_steps=1, batch_size=32)
    (c,) = np.flatnonzero(fresh.critic_selection_counts - counts)
    np.random.set_state(state)  # the same draws: the batch, then the actor
    data = fresh.replay_buffer.sample(32)
    a = int(np.random.randint(3))
    assert a == fresh.last_actor_index

    def first_adam_step(critic):
        actor = copy.deepcopy(actors_before[a])
        loss = -critic(data.observations, actor(data.observations)).mean()
        grads = th.autograd.grad(loss, list(actor.parameters()))
        lr = fresh.policy.actor_optimizers[a].param_groups[0]["lr"]
        return [p.detach() - lr * g / (g.abs() + 1e-8) for p, g in zip(actor.parameters(), grads, strict=True)]

    expected = first_adam_step(fresh.critic.members[c])
    for got, want in zip(fresh.actor.members[a].parameters(), expected, strict=True):
        th.testing.assert_close(got.detach(), want, rtol=0, atol=1e-7)
    other = first_adam_step(fresh.critic.members[(c + 1) % 3])
    assert not all(
        th.allclose(p.detach(), q, atol=1e-7) for p, q in zip(fresh.actor.members[a].parameters(), other, strict=True)
    )


def test_the_actor_to_update_is_drawn_uniformly():
    model = make(env="Pendulum-v1", n=4, m=2, seed=0, policy_kwargs={"net_arch": [4]})
    model.learn(40)
    draws = []
    for _ in range(2000):
        model.train(gradient_steps=1, batch_size=4)
        draws.append(model.last_actor_index)
    counts = np.bincount(draws, minlength=4)
    chi2 = float(((counts - 500.0) ** 2 / 500.0).sum())
    assert chi2 < 16.27, counts  # the chi-square 0.999 quantile with 3 degrees of freedom


def critic_sequence(seed, steps=30):
    model = make(n=2, m=4, seed=seed, critic_selection="random")
    model.learn(40)
    seq = []
    for _ in range(steps):
        counts = model.critic_selection_counts.copy()
        model.train(gradient_steps=1, batch_size=16)
        seq.append(int(np.flatnonzero(model.critic_selection_counts - counts)[0]))
    return seq


def test_random_critic_selection_follows_the_seed():
    a, b, c = critic_sequence(3), critic_sequence(3), critic_sequence(4)
    assert a == b
    assert a != c
    assert len(set(a)) > 1


def test_each_member_has_its_own_optimizer():
    model = make(n=3, m=2)
    optimizers = model.policy.actor_optimizers + model.policy.critic_optimizers
    assert len(optimizers) == 5 and len({id(o) for o in optimizers}) == 5
    for member, optimizer in zip([*model.actor.members, *model.critic.members], optimizers, strict=True):
        assert {id(p) for g in optimizer.param_groups for p in g["params"]} == {id(p) for p in member.parameters()}
    assert all(g["weight_decay"] == 1e-2 for o in model.policy.critic_optimizers for g in o.param_groups)
    assert all(g["weight_decay"] == 0 for o in model.policy.actor_optimizers for g in o.param_groups)
    assert all(g["lr"] == 1e-4 for o in model.policy.actor_optimizers for g in o.param_groups)
    assert all(g["lr"] == 1e-3 for o in model.policy.critic_optimizers for g in o.param_groups)


# ---------------------------------------------------------------- acting, architecture
def test_predict_is_the_mean_of_the_actors_and_there_are_no_targets():
    model = make(n=4, m=2, seed=0)
    set_fixed_weights(model, 3)
    obs = np.random.default_rng(0).uniform(-1, 1, (6, 10)).astype(np.float32)
    actions, _ = model.predict(obs, deterministic=True)
    each = np.stack([member(th.as_tensor(obs)).detach().numpy() for member in model.actor.members])
    expected = model.policy.unscale_action(each.mean(axis=0))
    np.testing.assert_allclose(actions, expected, rtol=1e-5, atol=1e-5)
    assert not any("target" in name for name in model.policy.state_dict())
    assert not hasattr(model, "actor_target") and not hasattr(model, "critic_target")


@pytest.mark.parametrize(("bounding", "layer_norm"), [("tanh", False), ("inverting-gradients", False), ("tanh", True)])
def test_batched_ensemble_equals_its_members(bounding, layer_norm):
    model = make(n=3, m=4, seed=0, policy_kwargs=dict(net_arch=[7, 6, 5], critic_layer_norm=layer_norm),
                 action_bounding=bounding)  # fmt: skip
    set_fixed_weights(model, 1)  # large weights (layer norms' gains and biases too): outputs well past the bounds
    obs = th.rand(11, 10) * 2 - 1
    acts = th.rand(3, 11, 2) * 2 - 1
    all_actions = model.actor(obs)
    assert all_actions.abs().max() <= 1.0
    for i, member in enumerate(model.actor.members):
        # a linear actor acts (and is bootstrapped) clipped to its bounds
        th.testing.assert_close(all_actions[i], member(obs) if bounding == "tanh" else member(obs).clamp(-1, 1))
    if bounding == "inverting-gradients":
        assert any(member(obs).abs().max() > 1.0 for member in model.actor.members)
    all_q = model.critic(obs, acts)  # [m, n, B]
    one_q = model.critic(obs, acts[0])  # [m, B]
    for j, member in enumerate(model.critic.members):
        th.testing.assert_close(one_q[j], member(obs, acts[0]).squeeze(1))
        for i in range(3):
            th.testing.assert_close(all_q[j, i], member(obs, acts[i]).squeeze(1))


def test_critics_with_layer_norm_ignore_the_scale_of_their_layers_and_keep_their_gains_out_of_l2(tmp_path):
    model = make(n=2, m=2, seed=0, policy_kwargs=dict(net_arch=[7, 6], critic_layer_norm=True))
    set_fixed_weights(model, 2)
    obs, acts = th.rand(5, 10) * 2 - 1, th.rand(5, 2) * 2 - 1
    q = model.critic(obs, acts)
    with th.no_grad():  # every hidden pre-activation normalised: the first layer's scale does not reach Q
        for member in model.critic.members:
            member.layers[0].weight.mul_(10.0)
            member.layers[0].bias.mul_(10.0)
    th.testing.assert_close(model.critic(obs, acts), q)
    plain = make(n=2, m=2, seed=0, policy_kwargs=dict(net_arch=[7, 6]))
    set_fixed_weights(plain, 2)
    assert not th.allclose(plain.critic(obs, acts), q)
    for optimizer, member in zip(model.policy.critic_optimizers, model.critic.members, strict=True):
        decays = {id(p): group["weight_decay"] for group in optimizer.param_groups for p in group["params"]}
        assert all(decays[id(p)] == 1e-2 for p in member.layers.parameters())
        assert all(decays[id(p)] == 0.0 for p in member.norms.parameters())
    model.save(tmp_path / "ln")
    loaded = MPQDPG.load(tmp_path / "ln", device="cpu")
    assert loaded.policy.critic_layer_norm and loaded.critic.members[0].norms is not None
    th.testing.assert_close(loaded.critic(obs, acts), q)


def test_paper_architecture_and_initialisation():
    model = MPQDPG("MlpPolicy", "RemusTracking-RT1-v0", device="cpu", seed=0)
    actor, critic = model.actor.members[0], model.critic.members[0]
    assert [tuple(layer.weight.shape) for layer in actor.layers] == [(400, 10), (300, 400), (2, 300)]
    assert [tuple(layer.weight.shape) for layer in critic.layers] == [(400, 10), (300, 402), (1, 300)]
    for net in (actor, critic):
        *hidden, last = net.layers
        assert last.weight.abs().max() <= 3e-3 and last.bias.abs().max() <= 3e-3
        for layer in hidden:
            bound = 1 / math.sqrt(layer.in_features)
            assert layer.weight.abs().max() <= bound and layer.weight.abs().max() > 0.9 * bound
    assert model.n_actors == 2 and model.n_critics == 2 and model.buffer_size == 10_000
    assert model.batch_size == 64 and model.gamma == 0.99 and model.critic_selection == "eabe"
    noise = model.action_noise
    assert isinstance(noise, OrnsteinUhlenbeckActionNoise)
    assert noise._theta == 0.15 and np.all(noise._sigma == 0.32) and noise._dt == 1.0


# ---------------------------------------------------------------- SB3 behaviour
def test_save_load_round_trip_and_continue(tmp_path):
    model = make(env="Pendulum-v1", n=2, m=3, seed=0)
    model.learn(150)
    obs = np.random.default_rng(0).uniform(-1, 1, (5, 3)).astype(np.float32)
    expected, _ = model.predict(obs, deterministic=True)
    model.save(tmp_path / "model")
    model.save_replay_buffer(tmp_path / "buffer")
    loaded = MPQDPG.load(tmp_path / "model", env=gym.make("Pendulum-v1"), device="cpu")
    np.testing.assert_array_equal(loaded.predict(obs, deterministic=True)[0], expected)
    assert loaded.last_actor_index == model.last_actor_index
    np.testing.assert_array_equal(loaded.critic_selection_counts, model.critic_selection_counts)
    optimizers = zip(model.policy.critic_optimizers + model.policy.actor_optimizers,
                     loaded.policy.critic_optimizers + loaded.policy.actor_optimizers, strict=True)  # fmt: skip
    for a, b in optimizers:  # every member's Adam moments and step count, the actors' too
        sa, sb = a.state_dict()["state"], b.state_dict()["state"]
        assert sa.keys() == sb.keys() and len(sa) > 0
        for k in sa:
            assert all(th.equal(sa[k][name], sb[k][name]) for name in ("exp_avg", "exp_avg_sq", "step"))
    loaded.set_env(make_vec_env("Pendulum-v1", n_envs=1, seed=1))
    loaded.load_replay_buffer(tmp_path / "buffer")
    assert loaded.replay_buffer.size() == model.replay_buffer.size() == 150
    for field in ("observations", "next_observations", "actions", "rewards", "dones"):
        np.testing.assert_array_equal(getattr(loaded.replay_buffer, field)[:150], getattr(model.replay_buffer, field)[:150])
    loaded.learn(60, reset_num_timesteps=False)
    assert loaded.num_timesteps == 210
    # the batched path still sees the trained weights after loading and training
    th.testing.assert_close(loaded.actor(th.as_tensor(obs))[1], loaded.actor.members[1](th.as_tensor(obs)))


def test_same_seed_same_results():
    def run(seed):
        model = make(n=2, m=3, seed=seed)
        model.learn(200)
        return snapshot(model)

    a, b, c = run(5), run(5), run(6)
    assert all(th.equal(a[k], b[k]) for k in a)
    assert not all(th.equal(a[k], c[k]) for k in a)


def test_the_callers_policy_kwargs_are_left_alone():
    policy_kwargs = {"net_arch": [8, 8]}
    make(policy_kwargs=policy_kwargs)
    assert policy_kwargs == {"net_arch": [8, 8]}


def test_get_set_parameters():
    a, b = make(seed=0), make(seed=1)
    b.set_parameters(a.get_parameters())
    obs = np.zeros((1, 10), dtype=np.float32)
    np.testing.assert_array_equal(a.predict(obs, deterministic=True)[0], b.predict(obs, deterministic=True)[0])


def test_vec_env_callbacks_and_evaluate_policy():
    class Count(BaseCallback):
        calls = 0

        def _on_step(self):
            Count.calls += 1
            return True

    env = make_vec_env("Pendulum-v1", n_envs=2, seed=0)
    model = make(env=env, n=2, m=2, seed=0, train_freq=(2, "step"), gradient_steps=-1,
                 action_noise=NormalActionNoise(np.zeros(1), 0.1 * np.ones(1)))  # fmt: skip
    model.learn(100, callback=Count())
    assert Count.calls == 50 and model.num_timesteps == 100
    # gradient_steps=-1: as many updates as transitions collected, 4 a rollout (2 steps x 2 envs), once past
    # learning_starts = 20 (rollouts 6..25)
    assert model._n_updates == 80
    mean, _ = evaluate_policy(model, env, n_eval_episodes=2)
    assert np.isfinite(mean)


def test_n_step_returns_use_the_buffers_discounts():
    from stable_baselines3.common.buffers import NStepReplayBuffer

    model = make(env="Pendulum-v1", n_steps=3, seed=0)
    model.learn(80)
    assert isinstance(model.replay_buffer, NStepReplayBuffer)
    data = model.replay_buffer.sample(16)
    gamma_l = data.discounts.double().numpy()[:, 0]
    np.testing.assert_allclose(gamma_l, 0.99**3, rtol=1e-6)  # no episode ended in the 80 steps: 3 steps each
    got = model.mpq_target(data)
    _q, eabe, c, best, target = independent_mpq(model, data, gamma_l)
    assert got.critic_index == c
    np.testing.assert_allclose(got.eabe.numpy(), eabe, rtol=1e-5, atol=1e-5)
    np.testing.assert_array_equal(got.next_action_index.numpy(), best)
    np.testing.assert_allclose(got.target.numpy(), target, rtol=1e-5, atol=1e-5)
    # and not the one-step discount: the target would differ
    assert not np.allclose(independent_mpq(model, data, np.full(16, 0.99))[4], target, rtol=1e-3)


def test_noise_off_and_lr_schedules():
    model = make(
        env="Pendulum-v1", action_noise=None, learning_rate=lambda p: 1e-3 * p, actor_learning_rate=lambda p: 1e-4 * (1 + p)
    )
    assert model.action_noise is None
    model.learn(100)
    lr = model.policy.actor_optimizers[0].param_groups[0]["lr"]
    assert 1e-4 <= lr < 1.05e-4  # progress remaining ~0 at the last update
    assert model.policy.critic_optimizers[0].param_groups[0]["lr"] < 1e-4


def test_smoke_learn_on_remus_tracking_with_tensorboard(tmp_path):
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    model = make(n=2, m=3, seed=0, tensorboard_log=str(tmp_path))
    model.learn(1100, log_interval=1)  # crosses an episode end (1000 steps): one dump
    assert model.num_timesteps == 1100 and model._episode_num == 1
    (run,) = tmp_path.glob("MPQDPG_1")
    events = EventAccumulator(str(run))
    events.Reload()
    tags = set(events.Tags()["scalars"])
    expected = {"train/critic_loss", "train/actor_loss", "train/q_mean", "train/eabe_max", "train/eabe_mean",
                "train/critic_index", "train/actor_index", "rollout/ep_rew_mean", "train/learning_rate",
                "train/actor_learning_rate", "train/n_updates", "train/actor_saturation"}  # fmt: skip
    expected |= {f"train/eabe_{j}" for j in range(3)} | {f"train/critic_{j}_selected" for j in range(3)}
    expected |= {f"train/actor_{i}_saturation" for i in range(2)}
    assert expected <= tags, expected - tags
    # the logged fractions are critic_selection_counts over the updates so far, at the dump (the episode's end)
    selected = np.array([events.Scalars(f"train/critic_{j}_selected")[-1].value for j in range(3)])
    n_dump = events.Scalars("train/n_updates")[-1].value
    counts_dump = np.round(selected * n_dump)
    np.testing.assert_allclose(selected * n_dump, counts_dump, atol=1e-3)
    since = model.critic_selection_counts - counts_dump  # the updates after the dump
    assert np.all(since >= 0) and since.sum() == model._n_updates - n_dump
    assert model._n_updates == 1100 - 20
    assert all(0.0 <= e.value <= 1.0 for e in events.Scalars("train/actor_saturation"))


def test_actor_saturation_reads_zero_for_fresh_actors_and_one_for_saturated_ones():
    model = make(n=2, m=2, seed=0)
    model.learn(64)  # fill the buffer past learning_starts
    model.train(gradient_steps=1, batch_size=32)
    logged = model.logger.name_to_value
    assert logged["train/actor_saturation"] == 0.0  # last layers start at +-3e-3
    assert logged["train/actor_0_saturation"] == logged["train/actor_1_saturation"] == 0.0
    with th.no_grad():
        model.actor.members[1].layers[-1].bias.fill_(-50.0)  # every tanh output of actor 1 at -1
    model.train(gradient_steps=1, batch_size=32)
    assert logged["train/actor_0_saturation"] == 0.0 and logged["train/actor_1_saturation"] == 1.0
    with th.no_grad():
        model.actor.members[0].layers[-1].bias.fill_(50.0)
    model.train(gradient_steps=1, batch_size=32)
    assert logged["train/actor_saturation"] == 1.0 and logged["train/actor_0_saturation"] == 1.0


def test_inverted_gradients_follow_hausknecht_and_stone():
    from sb3_mpqdpg.mpqdpg.policies import invert_gradients

    p = th.tensor([-0.5, 0.5, 1.5, -2.0, 0.0], requires_grad=True)
    grad = th.tensor([-1.0, 2.0, -1.0, 3.0, 4.0])  # dL/dp: < 0 asks to increase p
    (invert_gradients(p) * grad).sum().backward()
    # increase: g (1 - p) / 2; decrease: g (p + 1) / 2 (bounds [-1, 1])
    expected = th.tensor([-1.0 * 1.5 / 2, 2.0 * 1.5 / 2, -1.0 * -0.5 / 2, 3.0 * -1.0 / 2, 4.0 * 1.0 / 2])
    th.testing.assert_close(p.grad, expected)
    # gradient descent on a loss that always asks for more settles at the bound instead of passing it
    for sign in (1.0, -1.0):
        q = th.zeros(3, requires_grad=True)
        optimizer = th.optim.SGD([q], lr=0.5)
        for _ in range(100):
            optimizer.zero_grad()
            (-sign * invert_gradients(q)).sum().backward()
            optimizer.step()
        th.testing.assert_close(q.detach(), th.full((3,), sign))


@pytest.mark.parametrize(("bounding", "penalty"), [("tanh", None), ("inverting-gradients", None), ("tanh", 1e-3)])
def test_an_actor_at_its_bound_comes_back_only_with_inverted_gradients_or_a_preactivation_penalty(bounding, penalty):
    model = make(n=1, m=2, seed=0, action_bounding=bounding, actor_learning_rate=1e-2, preactivation_penalty=penalty)
    model.learn(64)  # fill the buffer past learning_starts
    with th.no_grad():
        model.actor.members[0].layers[-1].bias.fill_(-50.0)  # every action component far past -1
    obs = th.as_tensor(model.replay_buffer.observations[:64, 0])
    before = model.actor.members[0](obs).detach()
    preactivation_before = model.actor.members[0].preactivation(obs).detach()
    model.train(gradient_steps=20, batch_size=32)
    after = model.actor.members[0](obs).detach()
    if bounding == "tanh" and penalty is None:
        th.testing.assert_close(after, before)  # tanh'(-50) == 0: it never moves again
        assert model.logger.name_to_value["train/actor_saturation"] == 1.0
        assert "train/actor_preactivation_sq" not in model.logger.name_to_value
    elif bounding == "tanh":  # the penalty's gradient 2 lambda x does not vanish: the pre-activation shrinks
        preactivation = model.actor.members[0].preactivation(obs).detach()
        assert (preactivation - preactivation_before).min() > 0.1  # towards 0 on every component
        assert 0 < model.logger.name_to_value["train/actor_preactivation_sq"] < 50.0**2
    else:
        assert (after - before).min() > 0.1  # pushed back towards the bounds on every component
    # acting stays within the physical bounds either way
    actions, _ = model.predict(obs.numpy(), deterministic=True)
    assert np.all(actions >= model.action_space.low) and np.all(actions <= model.action_space.high)


def test_action_bounding_survives_save_and_load(tmp_path):
    model = make(env="Pendulum-v1", n=2, m=2, seed=0, action_bounding="inverting-gradients", preactivation_penalty=1e-3)
    model.learn(100)
    model.save(tmp_path / "model")
    loaded = MPQDPG.load(tmp_path / "model", device="cpu")
    assert loaded.action_bounding == "inverting-gradients" and loaded.preactivation_penalty == 1e-3
    assert all(member.action_bounding == "inverting-gradients" for member in loaded.actor.members)
    obs = np.random.default_rng(0).uniform(-1, 1, (5, 3)).astype(np.float32)
    np.testing.assert_array_equal(loaded.predict(obs, deterministic=True)[0], model.predict(obs, deterministic=True)[0])


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"action_bounding": "clip"}, "action_bounding"),
        ({"preactivation_penalty": 0.0}, "preactivation_penalty"),
        ({"preactivation_penalty": -1e-3}, "preactivation_penalty"),
        ({"preactivation_penalty": float("inf")}, "preactivation_penalty"),
        ({"preactivation_penalty": True}, "preactivation_penalty"),
        ({"n_actors": 0}, "n_actors"),
        ({"n_critics": 1}, "n_critics"),
        ({"n_actors": True}, "n_actors"),  # a bool is not a count, though Python takes True for 1
        ({"n_critics": 2.0}, "n_critics"),
        ({"batch_size": True}, "batch_size"),
        ({"actor_averaging": True}, "actor_averaging"),
        ({"critic_selection": "worst"}, "critic_selection"),
        ({"action_noise": "gaussian"}, "action_noise"),
        ({"policy_kwargs": {"critic_layer_norm": "yes"}}, "critic_layer_norm"),
    ],
)
def test_bad_arguments(kwargs, name):
    with pytest.raises(ValueError, match=name):
        MPQDPG("MlpPolicy", "Pendulum-v1", **kwargs)


def test_non_box_action_space_is_rejected():
    with pytest.raises(ValueError, match="Box"):
        MPQDPG("MlpPolicy", "CartPole-v1")


def test_denormals_are_flushed_only_while_learning():
    from sb3_mpqdpg.common.denormals import flush_denormals_enabled

    seen = []

    class Probe(BaseCallback):
        def _on_step(self):
            seen.append(flush_denormals_enabled())
            return True

    assert not flush_denormals_enabled()
    make(env="Pendulum-v1").learn(30, callback=Probe())
    assert all(seen) and not flush_denormals_enabled()


@pytest.mark.parametrize("name", ["batch_size", "buffer_size"])
@pytest.mark.parametrize("value", [0, -5, 2.5])
def test_sizes_below_one_are_a_value_error_naming_the_argument(name, value):
    with pytest.raises(ValueError, match=name):
        MPQDPG("MlpPolicy", "Pendulum-v1", **{name: value})


def test_loading_a_ddpg_zip_names_the_class_that_saved_it(tmp_path):
    from stable_baselines3 import DDPG

    DDPG("MlpPolicy", "Pendulum-v1", policy_kwargs={"net_arch": [8]}, device="cpu").save(tmp_path / "ddpg")
    with pytest.raises(ValueError, match=r"stable_baselines3\.td3\.policies"):
        MPQDPG.load(tmp_path / "ddpg.zip")
    with pytest.raises(ValueError, match="not saved by MPQDPG"):
        MPQDPG.load(str(tmp_path / "ddpg"))  # SB3's path without the suffix
    MPQDPG("MlpPolicy", "Pendulum-v1", policy_kwargs={"net_arch": [8]}, device="cpu").save(tmp_path / "mine")
    assert MPQDPG.load(tmp_path / "mine").n_actors == 2


def test_actor_averaging_leaves_learning_unchanged_and_acts_with_the_weight_average(tmp_path):
    kwargs = dict(policy_kwargs={"net_arch": [16]}, learning_starts=50, seed=3, device="cpu")
    plain = MPQDPG("MlpPolicy", "Pendulum-v1", **kwargs).learn(300)  # each built and trained in turn: the seed
    averaged = MPQDPG("MlpPolicy", "Pendulum-v1", actor_averaging=0.05, **kwargs).learn(300)  # sets numpy's global RNG
    live = {k: v for k, v in averaged.policy.state_dict().items() if not k.startswith("actor_average.")}
    for key, value in plain.policy.state_dict().items():  # the same actors and critics, bit for bit
        assert th.equal(value, live[key]), key
    obs = th.as_tensor(np.random.default_rng(0).uniform(-1, 1, (5, 3)), dtype=th.float32)
    with th.no_grad():
        mean_live = averaged.policy.actor(obs).mean(dim=0)
        mean_avg = averaged.policy.actor_average(obs).mean(dim=0)
    assert not th.allclose(mean_live, mean_avg)
    deterministic, _ = averaged.predict(obs.numpy(), deterministic=True)
    live_action, _ = averaged.predict(obs.numpy(), deterministic=False)
    np.testing.assert_allclose(deterministic, averaged.policy.unscale_action(mean_avg.numpy()), rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(live_action, averaged.policy.unscale_action(mean_live.numpy()), rtol=1e-5, atol=1e-6)
    # one update moves the average by tau towards the live weights
    before = [w.clone() for w in averaged.policy.actor_average.stacked()]
    averaged.policy.update_actor_average()
    for b, a, w in zip(before, averaged.policy.actor_average.stacked(), averaged.policy.actor.stacked(), strict=True):
        th.testing.assert_close(a, b + 0.05 * (w - b))
    averaged.save(tmp_path / "averaged")
    loaded = MPQDPG.load(tmp_path / "averaged")
    assert loaded.actor_averaging == 0.05
    np.testing.assert_allclose(
        loaded.predict(obs.numpy(), deterministic=True)[0], averaged.predict(obs.numpy(), deterministic=True)[0]
    )
    assert MPQDPG("MlpPolicy", "Pendulum-v1", **kwargs).policy.actor_average is None  # the paper's policy has none
    for bad in (0.0, 1.5, True, "0.1"):
        with pytest.raises(ValueError, match="actor_averaging"):
            MPQDPG("MlpPolicy", "Pendulum-v1", actor_averaging=bad, **kwargs)


def test_target_networks_give_the_bootstrap_values_and_follow_by_polyak_steps(tmp_path):
    model = make(n=3, m=4, seed=0, target_tau=0.1)
    set_fixed_weights(model, 7)  # every parameter, the targets' too: they differ from the live networks
    data = fixed_batch(np.random.default_rng(3))
    gamma_l = np.full(len(data.rewards), 0.99)
    q, eabe, c, best, target = independent_mpq(model, data, gamma_l, targets=True)
    got = model.mpq_target(data)
    np.testing.assert_allclose(th.stack(got.current_q).detach().numpy(), q, rtol=1e-5, atol=1e-5)  # live critics
    np.testing.assert_allclose(got.eabe.numpy(), eabe, rtol=1e-5, atol=1e-5)
    assert got.critic_index == c
    np.testing.assert_array_equal(got.next_action_index.numpy(), best)
    np.testing.assert_allclose(got.target.numpy(), target, rtol=1e-5, atol=1e-5)
    live = independent_mpq(model, data, gamma_l, targets=False)[-1]
    assert not np.allclose(live, target)  # the targets, not the live networks, gave it
    # one gradient step: one critic and one actor trained, every target moved by tau towards its live network
    model.learn(100)
    targets_before = [w.clone() for net in (model.policy.actor_target, model.policy.critic_target) for w in net.stacked()]
    one_step(model, batch_size=16)
    lives = [w for net in (model.actor, model.critic) for w in net.stacked()]
    targets_after = [w for net in (model.policy.actor_target, model.policy.critic_target) for w in net.stacked()]
    for b, a, w in zip(targets_before, targets_after, lives, strict=True):
        th.testing.assert_close(a, b + 0.1 * (w - b))
    # the targets never act, and they are saved
    obs = np.random.default_rng(0).uniform(-1, 1, (4, 10)).astype(np.float32)
    with th.no_grad():
        mean_live = model.actor(th.as_tensor(obs)).mean(dim=0).numpy()
    np.testing.assert_allclose(model.predict(obs, deterministic=True)[0], model.policy.unscale_action(mean_live), rtol=1e-5)
    model.save(tmp_path / "targets")
    loaded = MPQDPG.load(tmp_path / "targets", device="cpu")
    assert loaded.target_tau == 0.1
    for key, value in model.policy.state_dict().items():
        assert th.equal(value, loaded.policy.state_dict()[key]), key
    assert any(key.startswith("critic_target.") for key in loaded.policy.state_dict())
    for bad in (0.0, 1.5, True, "0.1"):
        with pytest.raises(ValueError, match="target_tau"):
            make(target_tau=bad)

"""Ours, all off by default: ocean currents, model uncertainty, sensor noise and actuator dynamics."""

import math
import pickle
from dataclasses import replace

import gymnasium as gym
import numpy as np
import pytest

import envs  # noqa: F401  (registers the env ids)
from envs import MAX_RUDDER, RemusCoefficients, RemusTrackingEnv, integrate
from envs.controllers import make_controller
from envs.disturbances import HYDRODYNAMIC_COEFFICIENTS, OceanCurrent, perturb_coefficients
from envs.remus_tracking import ENVELOPE_DISTANCE, ENVELOPE_SPEED, ENVELOPE_YAW_RATE
from envs.scenarios import SCENARIOS, scenario_kwargs

NOISE = {"x": 0.5, "y": 0.4, "psi": 0.03, "u": 0.05, "v": 0.02, "r": 0.01}


def _rollout(env, seed, steps=300, action_seed=1):
    """Observations, rewards and infos of ``steps`` random actions from ``reset(seed=seed)``."""
    actions = np.random.default_rng(action_seed).uniform(env.action_space.low, env.action_space.high, (steps, 2))
    obs, info = env.reset(seed=seed)
    out = [(obs, 0.0, info["state"])]
    for a in actions:
        obs, reward, terminated, truncated, info = env.step(a)
        out.append((obs, reward, info["state"]))
        if terminated or truncated:
            break
    return out


@pytest.mark.parametrize("kwargs", [dict(trajectory="RT1"), dict(trajectory="RT2", observation="tracking"),
                                    dict(trajectory="random", observation="tracking", reward="log")])  # fmt: skip
def test_a_zero_current_and_no_uncertainty_reproduce_the_nominal_env_bit_for_bit(kwargs):
    nominal = RemusTrackingEnv(**kwargs)
    zero = RemusTrackingEnv(**kwargs, current={"speed": 0.0}, coefficient_uncertainty=0.0,
                            sensor_noise={name: 0.0 for name in NOISE})  # fmt: skip
    for seed in (0, 7):
        for (o1, r1, s1), (o2, r2, s2) in zip(_rollout(nominal, seed), _rollout(zero, seed), strict=True):
            assert np.array_equal(o1, o2) and r1 == r2 and np.array_equal(s1, s2)


def test_a_constant_current_drifts_an_uncontrolled_vehicle_at_the_currents_velocity():
    speed, direction = 0.4, 2.0
    env = RemusTrackingEnv(current={"speed": speed, "direction": direction})
    still = RemusTrackingEnv()
    velocity = np.array([speed * math.cos(direction), speed * math.sin(direction)])
    # at rest relative to the water: it moves with the water and nothing else
    _, info = env.reset(seed=0, options={"eta": [3.0, -2.0, 0.5], "phi": [0.0, 0.0, 0.0]})
    for k in range(1, 201):
        _, _, _, _, info = env.step([0.0, 0.0])
        np.testing.assert_allclose(info["state"][:2], [3.0, -2.0] + velocity * 0.1 * k, rtol=0, atol=1e-9)
        np.testing.assert_allclose(info["current"], velocity, rtol=0, atol=1e-15)
    np.testing.assert_array_equal(info["state"][2:], [0.5, 0.0, 0.0, 0.0])
    # coasting at 1.5 m/s through the water: the still-water path, displaced by the current's drift
    start = {"eta": [0.0, 0.0, 0.3], "phi": [1.5, 0.1, 0.05]}
    env.reset(seed=0, options=start)
    still.reset(seed=0, options=start)
    for _ in range(200):
        _, _, _, _, moving = env.step([0.0, 0.0])
        _, _, _, _, calm = still.step([0.0, 0.0])
    np.testing.assert_allclose(moving["state"][:2] - calm["state"][:2], velocity * 20.0, rtol=0, atol=1e-9)
    np.testing.assert_allclose(moving["state"][2:], calm["state"][2:], rtol=0, atol=1e-12)


def test_a_current_is_drawn_per_episode_and_a_gauss_markov_one_wanders_about_its_mean_with_its_std():
    env = RemusTrackingEnv(current={"speed": (0.1, 0.5)})
    drawn = set()
    for seed in range(20):
        env.reset(seed=seed)
        _, _, _, _, info = env.step([0.0, 0.0])
        speed = float(np.hypot(*info["current"]))
        assert 0.1 <= speed <= 0.5
        drawn.add(round(speed, 6))
    assert len(drawn) == 20  # a new speed and direction at every reset
    current = OceanCurrent(speed=0.3, direction=1.0, model="gauss-markov", time_constant=5.0, speed_std=0.05,
                           direction_std=0.2)  # fmt: skip
    rng = np.random.default_rng(0)
    means, (speed, direction) = (0.3, 1.0), current.draw(rng)[2:]
    speeds, directions = [], []
    for _ in range(50_000):
        speed, direction = current.advance(means, speed, direction, 0.1, rng)
        speeds.append(speed)
        directions.append(direction)
    assert min(speeds) >= 0.0
    assert abs(np.mean(speeds) - 0.3) < 0.01 and abs(np.std(speeds) - 0.05) < 0.01
    assert abs(np.mean(directions) - 1.0) < 0.04 and abs(np.std(directions) - 0.2) < 0.04
    # correlated over its time constant: the lag-50 (5 s) autocorrelation is about exp(-1)
    s = np.array(speeds) - np.mean(speeds)
    assert abs(np.dot(s[:-50], s[50:]) / np.dot(s, s) - math.exp(-1.0)) < 0.1


def test_coefficient_uncertainty_scales_each_hydrodynamic_coefficient_within_k_and_keeps_the_controllers_model():
    nominal = RemusCoefficients()
    env = gym.make("RemusTracking-RT1-v0", coefficient_uncertainty=0.3)
    plants = []
    for seed in range(10):
        env.reset(seed=seed)
        plant = env.unwrapped.plant_coefficients
        plants.append(plant)
        for name in HYDRODYNAMIC_COEFFICIENTS:
            if getattr(nominal, name) != 0.0:
                assert 0.7 - 1e-12 <= getattr(plant, name) / getattr(nominal, name) <= 1.3 + 1e-12, name
        assert (plant.m, plant.xg, plant.Izz) == (nominal.m, nominal.xg, nominal.Izz)
        assert env.unwrapped.coefficients == nominal  # what the controllers are given
    assert len(set(plants)) == 10
    env.reset(seed=3)
    assert env.unwrapped.plant_coefficients == plants[3]  # seeded
    # the vehicle follows the perturbed model, not the nominal one
    env.reset(seed=3, options={"eta": [0, 0, 0], "phi": [1.0, 0.0, 0.0]})
    _, _, _, _, info = env.step([50.0, 0.1])
    np.testing.assert_allclose(info["state"], integrate((0, 0, 0, 1.0, 0, 0), (50.0, 0.1), 0.1, plants[3]), rtol=1e-12)
    assert perturb_coefficients(nominal, 0.0, np.random.default_rng(0)) == nominal


def test_a_fixed_perturbed_model_is_the_vehicle_while_controllers_keep_the_nominal_one():
    plant = replace(RemusCoefficients(), Xuu=-1.62 * 1.3, Nuud=-6.15 * 0.8)
    env = RemusTrackingEnv(plant_coefficients=plant)
    env.reset(seed=0, options={"eta": [0, 0, 0], "phi": [1.0, 0.0, 0.0]})
    _, _, _, _, info = env.step([30.0, -0.2])
    np.testing.assert_allclose(info["state"], integrate((0, 0, 0, 1.0, 0, 0), (30.0, -0.2), 0.1, plant), rtol=1e-12)
    assert env.coefficients == RemusCoefficients() and make_controller("los-pid", env).drag == 1.62


def test_a_mass_matrix_that_is_not_positive_definite_is_refused():
    with pytest.raises(ValueError, match="positive definite"):
        RemusCoefficients(Yvd=100.0)  # m - Yvd < 0: negative sway inertia
    with pytest.raises(ValueError, match="positive definite"):
        perturb_coefficients(replace(RemusCoefficients(), Yvd=29.0), 0.5, np.random.default_rng(1))


def test_sensor_noise_changes_what_is_seen_not_what_is_charged():
    env = RemusTrackingEnv(trajectory="RT1", observation="tracking", sensor_noise=NOISE)
    _, info = env.reset(seed=0)
    diffs = []
    for _ in range(1000):
        state = env.state
        xd, yd = env._ref_list[env._k]
        action = np.array([40.0, 0.05])
        _, reward, _, _, info = env.step(action)
        # the reward charges the true error
        assert reward == pytest.approx(-((state[0] - xd) ** 2 + (state[1] - yd) ** 2) - 0.001 * (40.0**2 + 0.05**2))
        diff = info["measured_state"] - info["state"]
        diff[2] = (diff[2] + math.pi) % (2 * math.pi) - math.pi
        diffs.append(diff)
    np.testing.assert_allclose(np.std(diffs, axis=0), [NOISE[k] for k in ("x", "y", "psi", "u", "v", "r")], rtol=0.1)
    np.testing.assert_allclose(np.mean(diffs, axis=0), 0.0, atol=0.05)
    # the observation is the measured state's: the same env without noise, put in the measured state, sees the same
    clean = RemusTrackingEnv(trajectory="RT1", observation="tracking")
    clean.reset(seed=0)
    clean._k, clean._state, clean._measured = env._k, tuple(env.measured_state), tuple(env.measured_state)
    np.testing.assert_array_equal(clean._observation(), env._observation())
    # and so do the classical controllers: LOS-PID acts on the measurement
    controller = make_controller("los-pid", env)
    action, _ = controller.predict(env._observation())
    np.testing.assert_allclose(action, controller.control(env.time, env.measured_state).clip(controller.low, controller.high),
                               rtol=1e-6)  # fmt: skip


def test_the_rudder_rate_limit_and_the_thruster_lag_shape_the_input_the_vehicle_feels():
    rate, lag = math.radians(20.0), 0.5
    env = RemusTrackingEnv(max_rudder_rate=rate, thrust_time_constant=lag)
    env.reset(seed=0)
    high = env.action_space.high.astype(np.float64)
    for k in range(1, 30):
        _, _, _, _, info = env.step(high)
        thrust, rudder = info["tau"]
        assert rudder == pytest.approx(min(k * rate * 0.1, MAX_RUDDER), rel=1e-9)
        assert thrust == pytest.approx(high[0] * (1.0 - math.exp(-k * 0.1 / lag)), rel=1e-9)
    # the reward charges what was felt
    assert info["effort_cost"] == pytest.approx(0.001 * (thrust**2 + rudder**2))
    env.reset(seed=0)
    _, _, _, _, info = env.step(-high)  # a new episode starts from a resting propeller and a centred rudder
    assert info["tau"][1] == pytest.approx(-rate * 0.1) and info["tau"][0] == pytest.approx(-high[0] * (1 - math.exp(-0.2)))


@pytest.mark.parametrize("name", list(SCENARIOS))
def test_every_scenario_starts_from_the_nominal_starts_and_is_seeded(name):
    nominal = gym.make("RemusTracking-RT2-v0")
    env = gym.make("RemusTracking-RT2-v0", **scenario_kwargs(name))
    for seed in range(3):
        np.testing.assert_array_equal(env.reset(seed=seed)[1]["state"], nominal.reset(seed=seed)[1]["state"])
    first = _rollout(env, 5, steps=50)
    again = _rollout(env, 5, steps=50)
    for (o1, r1, s1), (o2, r2, s2) in zip(first, again, strict=True):
        assert np.array_equal(o1, o2) and r1 == r2 and np.array_equal(s1, s2)
    pickle.loads(pickle.dumps(env.unwrapped))  # runs save their env


def test_a_mixture_runs_a_share_of_its_episodes_in_still_water_each_the_nominal_episode_bit_for_bit():
    kwargs = dict(trajectory="RT2", observation="tracking", reward="log")
    nominal = RemusTrackingEnv(**kwargs)
    disturbed = RemusTrackingEnv(**kwargs, **scenario_kwargs("combined"))
    mixed = RemusTrackingEnv(**kwargs, **scenario_kwargs("combined"), disturbance_probability=0.3)
    flags = [mixed.reset(seed=seed)[1]["disturbed"] for seed in range(200)]
    assert 0.2 < np.mean(flags) < 0.4
    calm, stormy = flags.index(False), flags.index(True)
    for (o1, r1, s1), (o2, r2, s2) in zip(_rollout(mixed, calm), _rollout(nominal, calm), strict=True):
        assert np.array_equal(o1, o2) and r1 == r2 and np.array_equal(s1, s2)
    assert mixed.plant_coefficients == mixed.coefficients
    rolled, rough = _rollout(mixed, stormy), _rollout(nominal, stormy)
    assert rolled[0][2].tolist() == rough[0][2].tolist()  # the same start, then the disturbances
    assert not np.array_equal(rolled[-1][2], rough[-1][2]) and mixed.plant_coefficients != mixed.coefficients
    # every episode disturbed (the default, no draw) or none: the full scenario and the nominal env, bit for bit
    for p, same in ((1.0, disturbed), (0.0, nominal)):
        env = RemusTrackingEnv(**kwargs, **scenario_kwargs("combined"), disturbance_probability=p)
        for (o1, r1, s1), (o2, r2, s2) in zip(_rollout(env, 3), _rollout(same, 3), strict=True):
            assert np.array_equal(o1, o2) and r1 == r2 and np.array_equal(s1, s2)


def test_no_admissible_option_makes_the_integrator_produce_a_non_finite_state():
    # every option at an admissible extreme, full random inputs: the vehicle may leave the envelope (the episode
    # then ends, diverged), but one step of the default integrator from any state it reaches stays finite
    env = RemusTrackingEnv(current={"speed": (0.0, 2.0), "model": "gauss-markov", "speed_std": 0.5, "direction_std": 1.0,
                                    "time_constant": 5.0},
                           coefficient_uncertainty=0.99, sensor_noise={k: 5 * v for k, v in NOISE.items()},
                           max_rudder_rate=0.05, thrust_time_constant=5.0)  # fmt: skip
    rng = np.random.default_rng(0)
    for seed in range(40):
        _, info = env.reset(seed=seed)
        for _ in range(1000):
            state = info["state"]
            _, _, terminated, truncated, info = env.step(rng.choice([-1.0, 1.0], 2) * env.action_space.high)
            step = integrate(state, info["tau"], env.Ts, env.plant_coefficients)
            assert all(map(math.isfinite, step)), (seed, state)
            assert np.all(np.isfinite(info["state"]))
            if terminated:
                s = info["state"]
                assert info["diverged"]
                e = np.hypot(*(s[:2] - info["reference"]))
                assert max(abs(s[3]), abs(s[4])) > ENVELOPE_SPEED or abs(s[5]) > ENVELOPE_YAW_RATE or e > ENVELOPE_DISTANCE
            if terminated or truncated:
                break


def test_an_env_pickled_before_sensor_noise_existed_measures_its_true_state():
    env = RemusTrackingEnv()
    env.reset(seed=0)
    env.step([10.0, 0.0])
    state = env.__getstate__() if hasattr(env, "__getstate__") else dict(env.__dict__)
    state = dict(state)
    del state["_measured"], state["_obs_affine"]  # nor kept the observation's affine map as floats
    old = RemusTrackingEnv.__new__(RemusTrackingEnv)
    old.__setstate__(pickle.loads(pickle.dumps(state)))
    np.testing.assert_array_equal(old.measured_state, env.state)
    np.testing.assert_array_equal(old.step([10.0, 0.0])[0], env.step([10.0, 0.0])[0])


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(current=-0.1), "current speed"),
        (dict(current={"speed": (0.5, 0.1)}), "low <= high"),
        (dict(current={"speed": 0.1, "model": "tidal"}), "current model"),
        (dict(current={"speed": 0.1, "drift": 1}), "unknown keys"),
        (dict(current={"speed": 0.1, "time_constant": 0.0}), "time_constant"),
        (dict(current={"speed": 0.1, "speed_std": -1.0}), "speed_std"),
        (dict(current="strong"), "current must be"),
        (dict(coefficient_uncertainty=1.0), "coefficient_uncertainty"),
        (dict(coefficient_uncertainty=-0.1), "coefficient_uncertainty"),
        (dict(plant_coefficients={"Xuu": -1.0}), "plant_coefficients"),
        (dict(sensor_noise={"x": -0.1}), "sensor_noise\\['x'\\]"),
        (dict(sensor_noise={"depth": 0.1}), "unknown keys"),
        (dict(sensor_noise=0.5), "sensor_noise must be"),
        (dict(max_rudder_rate=-1.0), "max_rudder_rate"),
        (dict(max_rudder_rate=0.0), "max_rudder_rate"),
        (dict(max_rudder_rate=True), "max_rudder_rate"),
        (dict(current={"speed": 0.1, "speed_std": True}), "speed_std"),
        (dict(current=True), "current must be"),
        (dict(current={"speed": 0.1, "direction": True}), "current direction"),
        (dict(current={"speed": 0.1, "direction": float("inf")}), "current direction"),
        (dict(coefficient_uncertainty=True), "coefficient_uncertainty"),
        (dict(disturbance_probability=True), "disturbance_probability"),
        (dict(thrust_time_constant=-0.5), "thrust_time_constant"),
        (dict(disturbance_probability=1.5), "disturbance_probability"),
        (dict(disturbance_probability=-0.1), "disturbance_probability"),
        (dict(disturbance_probability=float("nan")), "disturbance_probability"),
    ],
)
def test_bad_disturbance_options_are_refused_by_name(kwargs, match):
    with pytest.raises(ValueError, match=match):
        RemusTrackingEnv(**kwargs)


def test_an_unknown_scenario_is_refused_naming_the_scenarios():
    with pytest.raises(ValueError, match=r"unknown scenario 'storm'.*nominal"):
        scenario_kwargs("storm")


def test_pidnn_is_tuned_on_the_nominal_task_whatever_the_scenario(monkeypatch):
    from envs.controllers import pidnn

    tuned_on = []
    monkeypatch.setattr(pidnn, "_PSO_CACHE", {})
    monkeypatch.setattr(pidnn, "_pso", lambda env: tuned_on.append(env) or np.zeros(6))
    pidnn.pso_initial_weights(gym.make("RemusTracking-RT2-v0", **scenario_kwargs("combined")))
    (env,) = tuned_on
    assert env.current is None and env.sensor_noise is None and env.coefficient_uncertainty == 0.0
    assert env._actuators is None and env.plant_coefficients == env.coefficients and env.trajectory_name == "RT2"

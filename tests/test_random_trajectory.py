"""``trajectory="random"`` (ours): a feasible reference drawn at every reset, seeded, for a generalist policy."""

import math
import pickle

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env as gym_check_env

import envs  # registers RemusTracking-Random-v0
from envs import RANDOM_FAMILIES, RemusTrackingEnv, draw_reference
from envs.trajectories import (
    RANDOM_MAX_RADIUS,
    RANDOM_MIN_RADIUS,
    RANDOM_MIN_RADIUS_FLOOR,
    RANDOM_RADIUS_LAWS,
    RANDOM_SPEED_RANGE,
    RandomReference,
)
from envs.controllers.base import steady_turn_radius

DT = 0.05


def _speed_and_radius(reference, duration=100.0):
    """Speed and radius of curvature along ``reference`` by central differences (the shapes' own formulas aside)."""
    t = np.arange(-DT, duration + 2 * DT, DT)
    p = np.array([reference(s) for s in t])
    v = (p[2:] - p[:-2]) / (2 * DT)
    a = (p[2:] - 2 * p[1:-1] + p[:-2]) / DT**2
    speed = np.hypot(v[:, 0], v[:, 1])
    curvature = np.abs(v[:, 0] * a[:, 1] - v[:, 1] * a[:, 0]) / speed**3
    return speed, 1.0 / np.maximum(curvature, 1e-12), p


@pytest.mark.parametrize(
    ("min_radius", "radius_law"),
    [
        (RANDOM_MIN_RADIUS, "uniform"),
        (RANDOM_MIN_RADIUS_FLOOR, "uniform"),
        (24.0, "uniform"),
        (RANDOM_MIN_RADIUS_FLOOR, "curvature"),
        (24.0, "curvature"),
    ],
)
def test_every_drawn_reference_is_finite_and_feasible_for_the_vehicle(min_radius, radius_law):
    # the vehicle turns tighter than any drawn reference: its steady full-rudder turn
    assert steady_turn_radius() < RANDOM_MIN_RADIUS_FLOOR <= RANDOM_MIN_RADIUS
    seen, tightest = set(), math.inf
    lo, hi = RANDOM_SPEED_RANGE
    for seed in range(400):
        reference = draw_reference(np.random.default_rng(seed), 100.0, min_radius=min_radius, radius_law=radius_law)
        seen.add(reference.family)
        speed, radius, p = _speed_and_radius(reference)
        assert np.all(np.isfinite(p)), (seed, reference)
        np.testing.assert_allclose(p[1], [0.0, 0.0], atol=1e-12)  # every reference starts at the origin
        assert lo - 1e-3 <= speed.min() and speed.max() <= hi + 1e-3, (seed, reference, speed.min(), speed.max())
        assert radius.min() >= min_radius - 1e-2, (seed, reference, radius.min())
        tightest = min(tightest, radius.min())
    assert seen == set(RANDOM_FAMILIES)
    assert tightest < min_radius + 0.5  # the draws reach down to min_radius, not only to the default
    for seed in range(100):  # short episodes too (a spiral's radius changes at most 0.2 m/s)
        reference = draw_reference(np.random.default_rng(seed), 4.0, min_radius=min_radius, radius_law=radius_law)
        speed, radius, _ = _speed_and_radius(reference, 4.0)
        assert lo - 1e-3 <= speed.min() and speed.max() <= hi + 1e-3 and radius.min() >= min_radius - 1e-2


def test_the_env_draws_references_down_to_its_random_min_radius():
    def tightest(env):
        radii = []
        for seed in range(100):
            env.reset(seed=seed)
            radii.append(_speed_and_radius(env.reference)[1].min())
        return min(radii)

    default = RemusTrackingEnv("random", observation="tracking", random_families=["circle"])
    tight = RemusTrackingEnv("random", observation="tracking", random_families=["circle"], random_min_radius=6.5)
    assert RANDOM_MIN_RADIUS - 1e-2 <= tightest(default) and 6.5 - 1e-2 <= tightest(tight) < RANDOM_MIN_RADIUS


def test_the_curvature_law_draws_tight_circles_as_often_as_wide_ones():
    def radii(law):
        draws = [draw_reference(np.random.default_rng(s), 100.0, ("circle",), 6.5, law) for s in range(2000)]
        return np.array([d.params[0] for d in draws])

    uniform, curvature = radii("uniform"), radii("curvature")
    assert uniform.min() >= 6.5 and curvature.min() >= 6.5 and max(uniform.max(), curvature.max()) <= RANDOM_MAX_RADIUS
    # radius uniform: a half below (6.5 + 25) / 2; curvature uniform: a half below 1 / mean(1 / 6.5, 1 / 25)
    assert np.mean(uniform < 15.75) == pytest.approx(0.5, abs=0.04)
    assert np.mean(curvature < 2.0 / (1 / 6.5 + 1 / 25)) == pytest.approx(0.5, abs=0.04)
    assert np.mean(curvature < 8.0) > 2.5 * np.mean(uniform < 8.0)  # 25 % against 8 % of the circles below 8 m
    env = RemusTrackingEnv("random", observation="tracking", random_families=["circle"], random_radius_law="curvature")
    env.reset(seed=3)
    assert env.reference == draw_reference(np.random.default_rng(3), 100.0, ("circle",), RANDOM_MIN_RADIUS, "curvature")
    assert RANDOM_RADIUS_LAWS[0] == RemusTrackingEnv.random_radius_law == "uniform"


def test_the_start_heading_range_about_the_reference_is_an_option():
    def offsets(env):
        out = []
        for seed in range(200):
            env.reset(seed=seed)
            d0, d1 = env.reference(0.0), env.reference(env.Ts)
            chi = math.atan2(d1[1] - d0[1], d1[0] - d0[0])
            out.append(abs(math.remainder(env.state[2] - chi, 2 * math.pi)))
        return np.degrees(out)

    default = offsets(RemusTrackingEnv("random", observation="tracking"))
    wide = offsets(RemusTrackingEnv("random", observation="tracking", random_start_heading=math.pi / 2))
    assert default.max() <= 45.0 + 1e-9 and default.max() > 40.0
    assert wide.max() <= 90.0 + 1e-9 and wide.max() > 85.0 and np.mean(wide > 45.0) == pytest.approx(0.5, abs=0.1)


@pytest.mark.parametrize(
    ("reference", "speed", "radius"),
    [
        (RandomReference("line", (1.5,), 0.7), 1.5, math.inf),
        (RandomReference("circle", (10.0, 1.2, -1.0), -2.0), 1.2, 10.0),
        (RandomReference("sine", (0.8, 10.0, 50.0), 0.0), None, 0.8**2 / (10.0 * (2 * math.pi / 50.0) ** 2)),
    ],
)
def test_the_shapes_are_what_their_docstring_says(reference, speed, radius):
    s, rho, _ = _speed_and_radius(reference, 50.0)
    if speed is not None:
        np.testing.assert_allclose(s, speed, rtol=1e-4)
    if math.isfinite(radius):
        assert rho.min() == pytest.approx(radius, rel=1e-3)
    else:
        assert rho.min() > 1e6
    # RT2 is a sine of this family (U = 0.8, A = 10, P = 50), 40 m along x
    sine = RandomReference("sine", (0.8, 10.0, 50.0))
    np.testing.assert_allclose(sine(17.3) + np.array([-40.0, 0.0]), envs.rt2(17.3), atol=1e-12)


def test_spiral_goes_from_its_first_radius_to_its_last_around_a_fixed_centre():
    r0, r1, w, turn, duration = 20.0, 10.0, 0.08, 1.0, 100.0
    spiral = RandomReference("spiral", (r0, r1, w, turn, duration))
    centre = np.array([0.0, turn * r0])
    assert np.hypot(*(spiral(0.0) - centre)) == pytest.approx(r0)
    assert np.hypot(*(spiral(duration) - centre)) == pytest.approx(r1)
    assert np.hypot(*(spiral(50.0) - centre)) == pytest.approx(15.0)


def test_reset_draws_a_new_reference_and_start_from_the_seed():
    env = gym.make("RemusTracking-Random-v0")
    gym_check_env(env.unwrapped, skip_render_check=True)
    assert env.observation_space.shape == (19,)
    obs_a, info_a = env.reset(seed=5)
    ref_a = env.unwrapped.reference
    obs_b, _ = env.reset(seed=6)
    assert env.unwrapped.reference != ref_a and not np.allclose(obs_a, obs_b)
    obs_c, info_c = env.reset(seed=5)
    assert env.unwrapped.reference == ref_a
    np.testing.assert_array_equal(obs_c, obs_a)
    np.testing.assert_array_equal(info_c["state"], info_a["state"])
    for seed in range(50):
        _, info = env.reset(seed=seed)
        reference = env.unwrapped.reference
        x, y, psi = info["state"][:3]
        d0, d1 = reference(0.0), reference(0.1)
        assert info["reference"] == pytest.approx(d0)
        assert abs(x - d0[0]) <= 1.0 and abs(y - d0[1]) <= 1.0
        chi = math.atan2(d1[1] - d0[1], d1[0] - d0[0])
        assert abs(math.remainder(psi - chi, 2 * math.pi)) <= math.pi / 4 + 1e-9
        assert 1.0 <= info["state"][3] <= 1.5  # the paper's surge range
    # the episode follows the drawn reference: the reward is eq. (15) with it
    env.reset(seed=9)
    reference = env.unwrapped.reference
    _, _, _, _, info = env.step(np.array([30.0, 0.05]))
    assert info["reference"] == pytest.approx(reference(0.1))


def test_families_can_be_chosen_and_an_env_with_a_drawn_reference_pickles():
    env = RemusTrackingEnv("random", observation="tracking", random_families=["circle"])
    families = set()
    for seed in range(10):
        env.reset(seed=seed)
        families.add(env.reference.family)
    assert families == {"circle"}
    env.step(np.array([20.0, 0.0]))
    clone = pickle.loads(pickle.dumps(env))
    np.testing.assert_array_equal(clone.step(np.array([20.0, 0.1]))[0], env.step(np.array([20.0, 0.1]))[0])


@pytest.mark.parametrize(
    ("kwargs", "named"),
    [
        ({"random_families": ["circle", "helix"]}, "random_families"),
        ({"random_families": []}, "random_families"),
        ({"random_families": "circle"}, "random_families"),
        ({"random_min_radius": 6.0}, "random_min_radius"),
        ({"random_min_radius": 30.0}, "random_min_radius"),
        ({"random_min_radius": float("nan")}, "random_min_radius"),
        ({"random_min_radius": True}, "random_min_radius"),
        ({"random_min_radius": "8"}, "random_min_radius"),
        ({"random_radius_law": "log"}, "random_radius_law"),
        ({"random_radius_law": None}, "random_radius_law"),
        ({"random_start_heading": 0.0}, "random_start_heading"),
        ({"random_start_heading": 4.0}, "random_start_heading"),
        ({"random_start_heading": True}, "random_start_heading"),
        ({"random_start_heading": float("nan")}, "random_start_heading"),
        ({"observation": "paper"}, "observation='tracking'"),
    ],
)
def test_bad_random_arguments_name_themselves(kwargs, named):
    with pytest.raises(ValueError, match=named):
        RemusTrackingEnv("random", **{"observation": "tracking", **kwargs})


def test_an_unknown_trajectory_lists_random_among_the_allowed_values():
    with pytest.raises(ValueError, match="'random'"):
        RemusTrackingEnv("RT3")

"""Every published agent loads and replays, on the env options saved beside it (its formulation; a robust agent
without its training's disturbances), to the total its source.yml prints."""

from pathlib import Path

import gymnasium as gym
import pytest
import yaml

import sb3_mpqdpg  # noqa: F401  (registers the envs)
from envs.trajectories import FIXED_STARTS
from sb3_mpqdpg.evaluate import env_kwargs_of, load_model
from sb3_mpqdpg.rollout import run_episode
from sb3_mpqdpg.experiments.export import find_agents

AGENTS = Path(__file__).resolve().parents[1] / "trained_agents"
FOUND = find_agents(AGENTS, env_id=None, exp_id=None)


def test_every_env_has_a_published_mpqdpg_agent():
    published = {path.parent.name for path in find_agents(AGENTS, algo="mpqdpg")}
    assert published == {"RemusTracking-RT1-v0_1", "RemusTracking-RT2-v0_1", "RemusTracking-Random-v0_1"}


@pytest.mark.parametrize("path", FOUND, ids=[f"{p.parents[1].name}/{p.parent.name}" for p in FOUND])
def test_published_agent_replays_to_its_printed_total(path):
    source = yaml.safe_load((path.parent / "source.yml").read_text())
    env_id = path.stem
    entry = f"{source['algo']}:{path}"
    model = load_model(entry)
    record = run_episode(
        model, gym.make(env_id, **env_kwargs_of(entry)), seed=0, options=FIXED_STARTS.get(source["trajectory"])
    )
    assert record.total_reward == pytest.approx(source["fixed_start_replay"]["total_reward"], rel=1e-6, abs=2e-3)
    assert record.rms_error == pytest.approx(source["fixed_start_replay"]["rms_error"], abs=2e-3)

"""The Gymnasium environments: registered on import, pass gymnasium's checker, seeded episodes repeat,
and the planner as the policy reaches the goal."""

import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import pushlab.gym  # noqa: F401  (registers the environments)
from pushlab.control.stop_and_look import GOAL
from pushlab.geometry import Pose
from pushlab.params import ParamPrior
from pushlab.planning.planner import EdgePush, Planner, PlannerConfig

IDS = ("pushlab/PushModel-v0", "pushlab/Push-v0")


@pytest.mark.parametrize("env_id", IDS)
def test_check_env_passes(env_id):
    env = gymnasium.make(env_id)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the checker's warnings count as failures
        check_env(env.unwrapped, skip_render_check=True)
    env.close()


def _episode(env, seed, actions):
    obs, _ = env.reset(seed=seed)
    out = [obs]
    for a in actions:
        obs, reward, terminated, truncated, info = env.step(a)
        out.append((obs, reward, terminated, truncated, info))
        if terminated or truncated:
            break
    return out


def test_a_seed_gives_the_same_episode_and_another_seed_another():
    env = gymnasium.make("pushlab/PushModel-v0").unwrapped
    actions = np.random.default_rng(0).uniform(-1, 1, (4, 3))
    a, b = _episode(env, 5, actions), _episode(env, 5, actions)
    assert repr(a) == repr(b)
    assert not np.array_equal(a[0], _episode(env, 6, actions)[0])


def test_actions_and_planner_pushes_map_both_ways():
    env = gymnasium.make("pushlab/PushModel-v0").unwrapped
    env.reset(seed=0)
    push = EdgePush(edge=2, place=0.3, angle=-0.2, distance=0.04)
    back = env.edge_push(env.action_of(push))
    assert back.edge == 2 and back.place == pytest.approx(0.3) and back.angle == pytest.approx(-0.2)
    assert back.distance == pytest.approx(0.04)
    assert env.action_space.contains(env.action_of(push))


@pytest.mark.parametrize("env_id", IDS)
def test_the_planner_as_policy_reaches_the_goal(env_id):
    env = gymnasium.make(env_id).unwrapped
    obs, info = env.reset(seed=1)
    start_distance = info["perceived_distance"]
    prior = ParamPrior.table_4_2(env.shape.width)
    planner = Planner(env.shape, prior, PlannerConfig(), rng=np.random.default_rng(1))
    rewards, terminated, truncated = [], False, False
    while not (terminated or truncated):
        pose = Pose(obs[0] + GOAL.x, obs[1] + GOAL.y, obs[2] + GOAL.theta)
        obs, reward, terminated, truncated, info = env.step(env.action_of(planner.plan(pose, GOAL).edge_push))
        rewards.append(reward)
    assert terminated and info["fault"] is None and info["perceived_distance"] < 0.03
    assert info["pushes"] == len(rewards) <= 15
    # The rewards add up to the distance covered.
    assert sum(rewards) == pytest.approx(start_distance - info["perceived_distance"], abs=1e-12)

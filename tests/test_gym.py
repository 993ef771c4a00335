"""The Gymnasium environments (the push-at-a-time ones and the continuous one): registered on import, pass
gymnasium's checker, seeded episodes repeat, and the planner as the policy reaches the goal."""

import math
import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import pushlab.gym  # noqa: F401  (registers the environments)
from pushlab.control.stop_and_look import GOAL
from pushlab.errors import PushlabError
from pushlab.geometry import Polygon, Pose
from pushlab.params import ParamPrior
from pushlab.planning.planner import EdgePush, Planner, PlannerConfig

IDS = ("pushlab/PushModel-v0", "pushlab/Push-v0")
ELL = "polygon:-0.05,-0.06,0.05,-0.06,0.05,-0.01,0,-0.01,0,0.06,-0.05,0.06"
TURN = (0.10, 0.10, math.pi / 2)
OPTION_SETS = {
    "defaults": {},
    "shape-goal-render": {"shape": ELL, "goal": TURN, "material": "rubber", "render_mode": "rgb_array"},
    "random-goals-and-shapes": {"shape": ["box:0.10x0.15", ELL, Polygon.box(0.08, 0.08)], "goal": "random",
                                "render_mode": "rgb_array"},
}
# Every option set on the fast world; the MuJoCo world (6 s a check) with the set that changes most.
CASES = [(IDS[0], name) for name in OPTION_SETS] + [(IDS[1], "shape-goal-render")]


@pytest.mark.parametrize("env_id, options", CASES)
def test_check_env_passes(env_id, options):
    env = gymnasium.make(env_id, **OPTION_SETS[options])
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the checker's warnings count as failures
        check_env(env.unwrapped, skip_render_check="render_mode" not in OPTION_SETS[options])
    env.close()


@pytest.mark.parametrize("env_id", IDS)
def test_render_returns_an_image_of_the_scene(env_id):
    env = gymnasium.make(env_id, render_mode="rgb_array", goal=TURN)
    env.reset(seed=2)
    first = env.render()
    env.step(np.zeros(3))
    image = env.render()
    assert image.dtype == np.uint8 and image.ndim == 3 and image.shape[2] == 3 and image.shape[0] >= 200
    assert image.std() > 5 and not np.array_equal(first, image)  # a picture, and the push moved something
    plain = gymnasium.make(env_id).unwrapped
    plain.reset(seed=2)
    assert plain.render() is None  # no render_mode: nothing drawn


def test_options_set_the_shape_goal_and_start():
    env = gymnasium.make("pushlab/PushModel-v0", shape=ELL, goal=TURN).unwrapped
    obs, _ = env.reset(seed=0)
    assert env.shape.name == ELL and len(env.shape) == 6
    assert obs["desired_goal"] == pytest.approx(TURN)
    assert obs["observation"] == pytest.approx(obs["achieved_goal"] - obs["desired_goal"])
    obs, _ = env.reset(seed=0, options={"shape": "box:0.05x0.05", "goal": (0.2, -0.1, 0.5), "start": (0.01, 0, 0)})
    assert env.shape.width == pytest.approx(0.05) and obs["desired_goal"] == pytest.approx((0.2, -0.1, 0.5))
    assert env.world.true_pose().x == pytest.approx(0.01)
    random = gymnasium.make("pushlab/PushModel-v0", shape=[ELL, "box:0.10x0.15"], goal="random").unwrapped
    seen = [(random.reset(seed=s)[0]["desired_goal"].round(3).tolist(), len(random.shape)) for s in range(8)]
    assert len({str(g) for g, _ in seen}) == 8 and {n for _, n in seen} == {4, 6}
    for goal, _ in seen:
        assert 0.05 <= goal[0] <= 0.30 and abs(goal[1]) <= 0.15


def test_a_goal_outside_the_workspace_is_refused_naming_it():
    with pytest.raises(PushlabError, match="outside the workspace"):
        gymnasium.make("pushlab/PushModel-v0", goal=(0.9, 0.0, 0.0))


def test_a_vector_environment_steps_every_copy():
    envs = gymnasium.make_vec("pushlab/PushModel-v0", num_envs=3, vectorization_mode="sync", goal=TURN)
    obs, _ = envs.reset(seed=0)
    assert obs["achieved_goal"].shape == (3, 3)
    obs, reward, terminated, truncated, _ = envs.step(np.zeros((3, 3)))
    assert reward.shape == (3,) and len(set(np.round(obs["achieved_goal"][:, 0], 6))) == 3
    envs.close()


def _episode(env, seed, actions):
    obs, _ = env.reset(seed=seed)
    out = [obs]
    for a in actions:
        obs, reward, terminated, truncated, info = env.step(a)
        out.append((obs, reward, terminated, truncated, info))
        if terminated or truncated:
            break
    return out


@pytest.mark.parametrize("env_id, steps", [(IDS[0], 4), (IDS[1], 2)])
def test_a_seed_gives_the_same_episode_and_another_seed_another(env_id, steps):
    env = gymnasium.make(env_id, goal=TURN).unwrapped
    actions = np.random.default_rng(0).uniform(-1, 1, (steps, 3))
    a, b = _episode(env, 5, actions), _episode(env, 5, actions)
    assert repr(a) == repr(b)
    assert not np.array_equal(a[0]["achieved_goal"], _episode(env, 6, actions)[0]["achieved_goal"])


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
        pose = Pose(*obs["achieved_goal"])
        obs, reward, terminated, truncated, info = env.step(env.action_of(planner.plan(pose, GOAL).edge_push))
        rewards.append(reward)
    assert terminated and info["fault"] is None and info["perceived_distance"] < 0.03
    assert info["pushes"] == len(rewards) <= 15
    # The rewards add up to the distance covered.
    assert sum(rewards) == pytest.approx(start_distance - info["perceived_distance"], abs=1e-12)


STREAM = "pushlab/PushStream-v0"


@pytest.mark.parametrize("options", ["defaults", "shape-goal-render"])
def test_the_continuous_environment_passes_check_env(options):
    env = gymnasium.make(STREAM, **OPTION_SETS[options])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env.unwrapped, skip_render_check="render_mode" not in OPTION_SETS[options])
    env.close()


def test_the_continuous_environment_pushes_the_object_along_the_tip():
    """The tip starts 1 cm behind the box on the goal's line; driven straight at the goal for 1 s at 0.1 m/s it
    carries the box about 10 cm less the gap and the acceleration ramp, and the rewards add up to the distance
    covered."""
    env = gymnasium.make(STREAM, goal=(0.20, 0.0, 0.0)).unwrapped
    obs, info = env.reset(seed=3, options={"start": (0.0, 0.0, 0.0)})
    assert obs["observation"][3:] == pytest.approx((-0.05 - 0.005 - 0.01, 0.0), abs=0.003)  # tip, object frame
    start_distance, rewards = info["perceived_distance"], []
    for _ in range(50):
        obs, reward, terminated, truncated, info = env.step(np.array([0.5, 0.0]))
        rewards.append(reward)
    moved = env.world.true_pose()
    assert info["time_s"] == pytest.approx(0.04 + 50 * 0.02)
    assert 0.08 < moved.x < 0.10 and abs(moved.y) < 0.01  # 0.1 m of tip travel less the 1 cm gap and the ramp
    assert sum(rewards) == pytest.approx(start_distance - info["perceived_distance"], abs=1e-12)
    assert not terminated and not truncated


def test_the_continuous_environment_repeats_a_seed_and_refuses_bad_actions():
    env = gymnasium.make(STREAM, goal=TURN, max_steps=40).unwrapped
    actions = np.random.default_rng(0).uniform(-1, 1, (40, 2))
    a, b = _episode(env, 5, actions), _episode(env, 5, actions)
    assert repr(a) == repr(b) and a[-1][3]  # the same episode, truncated after max_steps
    assert not np.array_equal(a[0]["achieved_goal"], _episode(env, 6, actions)[0]["achieved_goal"])
    with pytest.raises(gymnasium.error.ResetNeeded, match="the episode has ended"):
        env.step(np.zeros(2))
    env.reset(seed=0)
    for bad in (np.array([np.nan, 0.0]), np.zeros(3), np.array([1j, 0])):
        with pytest.raises(ValueError, match="action must be 2 finite real numbers"):
            env.step(bad)
    with pytest.raises(PushlabError, match="max_steps"):
        gymnasium.make(STREAM, max_steps=0)


def test_the_continuous_environment_renders_the_scene():
    env = gymnasium.make(STREAM, render_mode="rgb_array")
    env.reset(seed=2)
    first = env.render()
    for _ in range(40):
        env.step(np.array([0.5, 0.0]))
    image = env.render()
    assert image.dtype == np.uint8 and image.shape == first.shape and image.shape[2] == 3
    assert image.std() > 5 and not np.array_equal(first, image)

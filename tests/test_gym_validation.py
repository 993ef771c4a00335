"""The Gymnasium environments follow the same rules as the API: wrong actions and settings are refused
with a message naming them, an unknown render mode is refused, and step() after the
episode's end or after close() raises gymnasium's error."""

import math

import gymnasium
import numpy as np
import pytest

import pushlab.gym  # noqa: F401  (registers the environments)
from pushlab.errors import PushlabError

ENV = "pushlab/PushModel-v0"


@pytest.mark.parametrize("action", [[math.nan, 0, 0], [0, math.inf, 0], [0, 0], [1j, 0, 0], ["a", "b", "c"]])
def test_a_bad_action_is_refused_naming_it(action):
    env = gymnasium.make(ENV).unwrapped
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action must be 3 finite real numbers"):
        env.step(np.array(action) if not isinstance(action[0], str) else action)


@pytest.mark.parametrize("kwargs, needle", [
    ({"max_pushes": -1}, "max_pushes must be between 1 and 1,000, got -1"),
    ({"max_pushes": 10**9}, "max_pushes must be between 1 and 1,000"),
    ({"max_pushes": 2.5}, "max_pushes must be an integer"),
    ({"tolerance": math.nan}, "tolerance must be a finite distance > 0, got nan"),
    ({"tolerance": -0.01}, "tolerance must be a finite distance > 0"),
])
def test_bad_settings_are_refused(kwargs, needle):
    with pytest.raises(PushlabError, match=needle):
        gymnasium.make(ENV, **kwargs)


def test_an_unknown_render_mode_is_refused():
    with pytest.raises(PushlabError, match="render_mode 'ansi': allowed None or 'rgb_array'"):
        gymnasium.make(ENV, render_mode="ansi")


def test_step_after_truncation_and_after_close_raises_gymnasiums_error():
    env = gymnasium.make(ENV, max_pushes=1, tolerance=1e-9).unwrapped
    env.reset(seed=0)
    *_, terminated, truncated, _ = env.step(np.zeros(3))
    assert terminated or truncated
    with pytest.raises(gymnasium.error.ResetNeeded, match="the episode has ended"):
        env.step(np.zeros(3))
    env.reset(seed=1)
    env.step(np.zeros(3))  # a reset starts a new episode
    env.close()
    with pytest.raises(gymnasium.error.ClosedEnvironmentError):
        env.step(np.zeros(3))
    with pytest.raises(gymnasium.error.ClosedEnvironmentError):
        env.reset(seed=0)


@pytest.mark.parametrize("kwargs, needle", [({"material": "wood"}, "unknown material 'wood'"),
                                            ({"world": "nosuch"}, "unknown world 'nosuch'")])
def test_an_unknown_material_or_world_is_refused_at_make(kwargs, needle):
    with pytest.raises(PushlabError, match=needle):
        gymnasium.make(ENV, **kwargs)

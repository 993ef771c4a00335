"""`pushlab bench`'s Gymnasium part: steps counted over whole episodes (a single and a vector environment),
and a bad --gym-seconds refused in one line."""

import gymnasium
import pytest

import pushlab.gym  # noqa: F401  (registers the environments)
from pushlab.cli import main
from pushlab.commands.bench import gym_table, steps_per_s


@pytest.mark.parametrize("n_envs", [1, 3])
def test_steps_are_counted_per_copy_and_episodes_end(n_envs):
    env = (gymnasium.make("pushlab/PushModel-v0", max_pushes=2) if n_envs == 1 else
           gymnasium.make_vec("pushlab/PushModel-v0", num_envs=n_envs, vectorization_mode="sync", max_pushes=2))
    rate, episodes, steps = steps_per_s(env, seconds=0.3, n_envs=n_envs)
    assert rate > 0 and steps > 0 and steps % n_envs == 0
    # an episode is truncated after 2 pushes at the latest; a vector copy spends one more step on its
    # reset (gymnasium's next-step autoreset)
    per_episode = 2 if n_envs == 1 else 3
    assert episodes >= steps // per_episode - n_envs
    row = {"id": "pushlab/PushModel-v0", "options": "x", "steps_per_s": rate, "episodes": episodes, "steps": steps}
    assert f"({steps} steps, {episodes} episodes)" in gym_table([row])


@pytest.mark.parametrize("value", ["-1", "nan", "601"])
def test_bad_gym_seconds_is_one_line_and_exit_2(value, capsys):
    assert main(["bench", "--gym-seconds", value]) == 2
    err = capsys.readouterr().err
    assert "--gym-seconds must be a number of seconds in [0, 600]" in err and len(err.strip().splitlines()) == 1

"""StreamPanda: the Panda follows the velocity stream (mink IK each physics step) in the continuous world."""

from __future__ import annotations

import numpy as np
import pytest

from pushlab.errors import PushlabError
from pushlab.experiments.tracking import TrackConfig, run
from pushlab.geometry import Pose
from pushlab.world import World
from pushlab.world.arm.stream_arm import StreamPanda
from pushlab.world.stream import V_MAX, ContinuousWorld

pytestmark = pytest.mark.timeout(300)


def _world(**kw) -> ContinuousWorld:
    return ContinuousWorld(World(material="paper", seed=0, start_pose=Pose(0.0, 0.0, 0.0), perception="perfect",
                                 actuation_noise=False, pusher=StreamPanda(), **kw))


def test_the_push_point_follows_a_straight_stream_within_the_speed_limit():
    world = _world()
    arm = world.tip
    world.place_tip([-0.20, 0.0])  # 15 cm behind the box's -x edge: free motion only
    assert np.linalg.norm(world.tip_position() - [-0.20, 0.0]) < 1e-3
    start, first = world.tip_position(), len(arm.lag)
    for _ in range(50):  # 1 s at 0.05 m/s along +x
        world.command([0.05, 0.0], 0.02)
    lag = np.array(arm.lag[first:])
    assert len(lag) == 500
    assert np.max(lag[100:]) < 1e-3  # after the first 0.2 s: measured 0.07 mm
    assert np.linalg.norm(world.tip_position() - start - [0.05, 0.0]) < 1e-3
    # 0.5 m/s asked for, away from the box: the push point keeps to V_MAX.
    seen = [world.tip_position()]
    for _ in range(25):
        world.command([-0.5, 0.0], 0.02)
        seen.append(world.tip_position())
    speed = np.linalg.norm(np.diff(seen, axis=0), axis=1) / 0.02
    assert np.max(speed) <= 1.05 * V_MAX and np.max(speed) > 0.9 * V_MAX
    assert arm.faults == []


def test_the_hand_touching_a_box_too_tall_for_the_stylus_is_an_unwanted_contact():
    # A 20 cm box: the push point at its mid height puts the fingers (6 cm above the push point) against its side.
    world = _world(box_size=(0.10, 0.15, 0.20))
    world.place_tip([-0.09, 0.0])
    assert world.tip.faults == []
    for _ in range(50):
        world.command([0.05, 0.0], 0.02)
    assert world.tip.faults and world.tip.faults[0].startswith("unwanted contact: arm geom panda/")
    assert "touched the box while streaming" in world.tip.faults[0]


def test_track_with_the_panda_on_a_line_keeps_contact_and_tracks():
    _, out, _ = run(TrackConfig(path="line:0.10", pusher="panda", perception="mocap"))
    # Measured (seed 0): mean 1.2 mm, max 2.5 mm, contact lost at most 0.04 s, lag median 0.21 mm, max 0.54 mm.
    assert out["pos_err_mean_mm"] < 3.0 and out["pos_err_max_mm"] < 5.0
    assert out["contact_lost_max_s"] <= 0.1
    assert out["arm_lag_max_mm"] < 1.5 and out["arm_faults"] == []


@pytest.mark.parametrize("kw, needle", [
    ({"pusher": "arm"}, "--pusher 'arm': allowed tip, panda"),
    ({"pusher": "panda", "world": "model"}, "--pusher panda needs the MuJoCo world"),
])
def test_bad_pusher_is_refused_in_one_line(kw, needle):
    with pytest.raises(PushlabError) as err:
        TrackConfig(path="line:0.10", **kw).check()
    assert needle in str(err.value) and "\n" not in str(err.value)

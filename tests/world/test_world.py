"""World interface: materials, refusal of bad input, determinism, tracker error."""

import math

import numpy as np
import pytest

from pushlab.errors import PushlabError
from pushlab.geometry import Pose
from pushlab.push import Push
from pushlab.world import World, get_material
from pushlab.world.materials import MATERIALS


def test_materials_table_4_1_and_order():
    assert {n: m.mass for n, m in MATERIALS.items()} == {"paper": 0.220, "acrylic": 0.350, "cotton": 0.190,
                                                          "rubber": 0.195}
    mus = {n: m.mu_s for n, m in MATERIALS.items()}
    assert min(mus, key=mus.get) == "acrylic" and max(mus, key=mus.get) == "rubber"
    assert all(0.4 <= m.mu_p <= 0.8 for m in MATERIALS.values())
    assert all(0.2 <= m.mu_s <= 0.5 for m in MATERIALS.values())


def test_unknown_material_refused_with_list():
    with pytest.raises(PushlabError, match=r"'wood'.*paper, acrylic, cotton, rubber"):
        get_material("wood")
    with pytest.raises(PushlabError, match="'steel'"):
        World("steel")


def test_bad_perception_refused():
    with pytest.raises(PushlabError, match="'camera'"):
        World(perception="camera")


def test_same_seed_same_numbers():
    def run(seed):
        w = World("paper", seed=seed, actuation_noise=True)
        w.execute(Push.planned((-0.05, 0.01), 0.0, 0.04))
        return np.concatenate([w.true_pose().as_array(), w.observe().as_array()])

    a, b, c = run(5), run(5), run(6)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)


def test_centre_of_friction_moves_with_offset():
    w = World("paper", seed=0, cof_offset=(0.005, -0.004), perception="perfect")
    assert np.allclose(w.config.centre_of_friction(), [0.005, -0.004])


@pytest.fixture(scope="module")
def tracker_errors():
    """Signed errors (x, y m; theta rad) of World.observe over 100 random box poses, seed 1: the scanner's
    defaults (range noise, per-sweep tilt and pan jitter, per-line jitter), tracker started 1 cm / 3 deg off,
    5 scans averaged."""
    return World("paper", seed=1, actuation_noise=False).perception_errors(100, np.random.default_rng(1))


def test_tracker_error_in_thesis_range(tracker_errors):
    # Thesis 3.1: 1-2 cm, 1-5 deg. Measured (MEASURED in tracker.py): 1.49 cm, 2.35 deg.
    trans = np.hypot(tracker_errors[:, 0], tracker_errors[:, 1])
    rot = np.abs(tracker_errors[:, 2])
    assert 0.01 <= np.mean(trans) <= 0.02
    assert 1.0 <= math.degrees(np.mean(rot)) <= 5.0


def test_tracker_is_unbiased(tracker_errors):
    # The mean signed error in x and in y is within 3 standard errors of zero over the poses (the old
    # extents fit saw the box 1.5 cm nearer the scanner in x: side-face hits, sparse far-edge sampling).
    n = len(tracker_errors)
    for axis in (0, 1):
        mean = tracker_errors[:, axis].mean()
        se = tracker_errors[:, axis].std(ddof=1) / math.sqrt(n)
        assert abs(mean) <= 3.0 * se, (axis, mean, se)


def test_perfect_perception_is_true_pose():
    w = World("acrylic", seed=2, perception="perfect", start_pose=Pose(0.01, -0.02, 0.0))
    assert w.observe() == w.true_pose()


def test_unwanted_contact_reported():
    w = World("paper", seed=0, actuation_noise=False)
    assert "unwanted contact" in w.execute(Push((0.0, 0.0), 0.0, 0.04))


def test_tracker_follows_a_box_moved_farther_than_its_gate():
    # The baseline pushes the whole 20 cm at once: the tracker must still find the box there.
    world = World(material="paper", seed=3, start_pose=Pose(0.0, 0.0, 0.0), actuation_noise=False)
    world.observe()
    world.reset(Pose(0.21, 0.01, 0.05))
    world._estimate = Pose(0.0, 0.0, 0.0)  # the tracker's last estimate is still the start
    seen = world.observe()
    assert abs(seen.x - 0.21) < 0.03 and abs(seen.y - 0.01) < 0.03


def test_a_pusher_object_can_be_passed_in():
    from pushlab.world.pusher import TipPusher

    world = World(material="paper", seed=0, pusher=TipPusher(speed=0.02), perception="perfect",
                  actuation_noise=False)
    assert world.execute(Push((-0.08, 0.0), 0.0, 0.05)) is None
    assert world.true_pose().x > 0.005


def test_the_pusher_plans_on_the_perceived_pose():
    from pushlab.world.pusher import TipPusher

    class RecordingTip(TipPusher):
        def execute(self, sim, push, believed_box=None):
            self.believed = believed_box
            return super().execute(sim, push, believed_box)

    tip = RecordingTip()
    world = World(material="paper", seed=2, pusher=tip, actuation_noise=False)
    seen = world.observe()
    world.execute(Push((-0.08, 0.0), 0.0, 0.03))
    assert tip.believed == seen and tip.believed != world.true_pose()
    q = world.sim.qpos_with_box(Pose(0.1, 0.2, 0.3))
    assert list(q[world.sim.box_qpos:world.sim.box_qpos + 4]) == [0.1, 0.2, 0.0, 0.3]
    assert world.sim.box_pose() != Pose(0.1, 0.2, 0.3)

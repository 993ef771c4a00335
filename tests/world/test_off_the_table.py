"""A box pushed continuously over the table's edge: the world says it has left the table and the loop stops there,
where pushing on would push nothing."""

import pytest

from pushlab.control.continuous import OpenLoop, run_tracking, summary
from pushlab.control.pusher_slider import PusherSlider
from pushlab.control.references import make_reference
from pushlab.errors import PushlabError
from pushlab.experiments.tracking import track
from pushlab.geometry import Pose
from pushlab.params import ParamPrior
from pushlab.perception.stream_sensors import PerfectSensor
from pushlab.shapes import parse_shape
from pushlab.world import World
from pushlab.world.scene import TABLE_CENTRE, TABLE_HALF
from pushlab.world.stream import FALLEN, ContinuousWorld, StreamTip

EDGE_X = TABLE_CENTRE[0] + TABLE_HALF[0]  # m, world: the table's +x edge


def _world(start: Pose) -> ContinuousWorld:
    return ContinuousWorld(World("paper", seed=0, start_pose=start, perception="perfect", actuation_noise=False,
                                 pusher=StreamTip()))


def test_a_box_resting_on_the_table_is_on_it_and_one_dropped_past_its_edge_is_not():
    world = _world(Pose(EDGE_X - 0.2, 0.0, 0.0))
    assert world.on_table()
    world.sim.set_box_pose(Pose(EDGE_X + 0.2, 0.0, 0.0))
    world.sim.settle(max_time=0.3)
    assert world.sim.box_height() < -FALLEN and not world.on_table()


def test_a_line_pushed_over_the_edge_stops_when_the_box_drops_and_says_when():
    shape = parse_shape("box:0.10x0.15")
    start = Pose(EDGE_X - 0.08, 0.0, 0.0)
    world = _world(start)
    centre = Pose(TABLE_CENTRE[0], TABLE_CENTRE[1], 0.0)
    middle = _world(centre)
    settled = middle.time
    with pytest.raises(PushlabError, match="on the table"):  # no edge's path keeps it on: refused before a step
        track(middle, PerfectSensor(), shape, centre, "line:1.0", 0.05)
    assert middle.time == settled
    # Played open loop all the same (as an object shoved towards the edge might be), the loop stops at the drop.
    slider = PusherSlider.for_edge(shape, 3, ParamPrior.for_shape(shape).mean())  # normal +x
    reference = make_reference("line:0.25", slider, start, 0.05)  # 0.17 m past the edge
    record = run_tracking(world, PerfectSensor(), slider, reference, OpenLoop(slider, reference), 0.02)
    assert record.left_table is not None and summary(record, reference)["left_table_s"] == record.left_table
    assert record.time[-1] == record.left_table < reference.duration - 1.0  # stopped, not run to the end
    assert not world.on_table()
    # The box (it cannot tip) drops once its footprint's back is past the edge: the run ends within 2 cm of that.
    back = record.true[-1][0] + float(shape.vertices[:, 0].min())
    assert EDGE_X - 0.005 < back < EDGE_X + 0.02, back

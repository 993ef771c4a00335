"""The world builds any outline: extruded convex pieces, support inside the outline, mass by area, the
centre of friction at the area centroid, concave contact, and the tracker's fit of the outline's top face."""

import math

import numpy as np
import pytest

from pushlab.geometry import DISC_ORDER, Polygon
from pushlab.push import Push
from pushlab.world import World
from pushlab.world.scene import DEFAULT_BOX_SIZE, SceneConfig, areal_density, build_scene, compile_scene

# m: a U open towards +x (a 2 cm slot 5 cm deep), and a right triangle whose origin is its corner.
SLOT = Polygon([[-0.05, -0.05], [0.05, -0.05], [0.05, -0.01], [0, -0.01], [0, 0.01], [0.05, 0.01], [0.05, 0.05],
                [-0.05, 0.05]], name="slot")
CORNER_TRIANGLE = Polygon([[0.0, 0.0], [0.12, 0.0], [0.0, 0.12]], name="triangle")


def test_non_convex_outline_is_built_of_convex_prisms_with_support_inside():
    cfg = SceneConfig.make("paper", shape=SLOT)
    model, _ = compile_scene(build_scene(cfg))
    hulls = [model.geom(i).name for i in range(model.ngeom) if model.geom(i).name.startswith("box_hull")]
    assert len(hulls) >= 2
    assert np.all(SLOT.signed_distance(cfg.support_points()) < 0)
    assert cfg.object_mass == pytest.approx(areal_density(cfg.material) * SLOT.area)
    assert areal_density(cfg.material) * DEFAULT_BOX_SIZE[0] * DEFAULT_BOX_SIZE[1] == pytest.approx(0.220)


@pytest.mark.parametrize("support", ["grid", "feet"])
def test_centre_of_friction_sits_at_the_area_centroid(support):
    cfg = SceneConfig.make("paper", shape=CORNER_TRIANGLE, support=support, cof_offset=(0.004, -0.002))
    mu = cfg.support_friction()
    assert np.all(mu > 0) and mu.mean() == pytest.approx(cfg.material.mu_s)
    assert mu @ cfg.support_points() / mu.sum() == pytest.approx(CORNER_TRIANGLE.centroid + [0.004, -0.002])


def test_a_tip_in_the_slot_pushes_its_bottom():
    # The tip (radius 5 mm) runs along -x from x = 0.10 to -0.025 into the slot: it first touches the slot's bottom
    # at x = 0 with its centre at 0.005, so the U moves 0.03 m (0.08 on the hull at x = 0.05).
    world = World("paper", seed=0, shape=SLOT, perception="perfect", actuation_noise=False)
    world.execute(Push((0.10, 0.0), math.pi, 0.125))
    moved = world.true_pose()
    assert moved.x == pytest.approx(-0.03, abs=0.003)
    assert abs(moved.y) < 0.005 and abs(moved.theta) < math.radians(3)


@pytest.mark.parametrize("shape", [CORNER_TRIANGLE, SLOT,
                                   Polygon(0.05 * np.stack([np.cos(np.linspace(0, 2 * np.pi, 41)[:-1]),
                                                            np.sin(np.linspace(0, 2 * np.pi, 41)[:-1])], 1))])
def test_tracker_fits_any_outline_within_the_thesis_error(shape):
    e = World("paper", seed=4, shape=shape, actuation_noise=False).perception_errors(15, np.random.default_rng(4))
    assert np.mean(np.hypot(e[:, 0], e[:, 1])) < 0.02
    if shape.symmetry_order >= DISC_ORDER:
        assert np.all(e[:, 2] == 0.0)  # a disc: position only
    else:
        assert math.degrees(np.mean(np.abs(e[:, 2]))) < 5.0

"""The stop-and-look world's simulated time: the physics' and one second a laser sweep."""

from pushlab.push import Push
from pushlab.world import World
from pushlab.world.world import SCANS_PER_OBSERVATION, SWEEP_SECONDS


def test_a_look_costs_five_sweeps_and_a_push_its_physics_time():
    world = World("paper", seed=3, actuation_noise=False)
    t0 = world.simulated_time()
    world.observe()
    assert world.simulated_time() - t0 == SCANS_PER_OBSERVATION * SWEEP_SECONDS
    t1, physics = world.simulated_time(), world.sim.time
    assert world.execute(Push((-0.08, 0.0), 0.0, 0.04)) is None
    assert world.simulated_time() - t1 == world.sim.time - physics > 0.04 / 0.2  # the stroke at 0.2 m/s at least

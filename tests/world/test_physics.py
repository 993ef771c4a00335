"""The MuJoCo world against physics: central push, sliding force, spin torque, tau reading."""

import math

import mujoco
import numpy as np
import pytest

from pushlab.geometry import Pose
from pushlab.params import GRAVITY
from pushlab.push import Push
from pushlab.world.pusher import PUSH_HEIGHT, TipPusher
from pushlab.world.scene import SceneConfig, build_scene, compile_scene
from pushlab.world.sim import Sim
from pushlab.world.world import World


def uniform_mean_distance(width, length, n=400):
    """Mean distance (m) of a width x length rectangle's area from its centre (midpoint rule)."""
    xs = (np.arange(n) + 0.5) / n * width - width / 2
    ys = (np.arange(n) + 0.5) / n * length - length / 2
    return float(np.hypot(*np.meshgrid(xs, ys)).mean())


def make_sim(material, support=None, spin_servo=False):
    cfg = SceneConfig.make(material, support=support)
    spec = build_scene(cfg)
    tip = TipPusher()
    tip.attach(spec, cfg)
    if spin_servo:
        act = spec.add_actuator(name="spin", target="box_yaw", trntype=mujoco.mjtTrn.mjTRN_JOINT)
        act.set_to_velocity(kv=5.0)
    model, data = compile_scene(spec)
    sim = Sim(model, data)
    tip.bind(sim)
    sim.settle()
    return cfg, sim, tip


def test_push_through_centre_translates_without_turning():
    world = World("paper", seed=0, perception="perfect", actuation_noise=False)
    after = world.rollout(Pose(0.0, 0.0, 0.0), Push.planned((-0.05, 0.0), 0.0, 0.04))
    assert after.x > 0.035
    assert abs(after.y) < 1e-3
    assert abs(after.theta) < math.radians(0.5)


@pytest.mark.parametrize("material", ["paper", "acrylic"])
def test_steady_sliding_force_is_mu_m_g(material):
    # Quasi-static: at 1 cm/s. (At the default 5 cm/s MuJoCo's soft contacts add ~12%.)
    cfg, sim, tip = make_sim(material)
    speed, start, goal = 0.01, np.array([-0.06, 0.0, PUSH_HEIGHT]), np.array([0.0, 0.0, PUSH_HEIGHT])
    n = int(np.linalg.norm(goal - start) / (speed * sim.dt))
    forces = []
    tip._target = start.copy()
    for k in range(1, n + 1):
        tip._target, tip._velocity = start + (goal - start) * k / n, (goal - start) / (n * sim.dt)
        sim.step(lambda: tip._write(sim))
        forces.append(sim.contact_force_on_box(tip.contact_geoms)[0])
    steady = float(np.mean(forces[int(0.6 * n):]))
    expected = cfg.material.mu_s * cfg.material.mass * GRAVITY
    assert steady == pytest.approx(expected, rel=0.05)


def spin_torque(material, support=None, omega=0.5):
    """Mean torque (N m) a velocity servo needs to spin the box in place at omega (rad/s)."""
    cfg, sim, _ = make_sim(material, support, spin_servo=True)
    sim.data.ctrl[0] = omega
    torques = []
    for _ in range(400):
        sim.step()
        torques.append(sim.data.actuator_force[0])
    assert sim.data.qvel[sim.box_dof + 3] == pytest.approx(omega, rel=0.05)
    return cfg, float(np.mean(torques[200:]))


@pytest.mark.xfail(strict=True, reason="MuJoCo's contact solver gathers the normal force on the outer grid "
                   "spheres while they slide: measured 1.43 x the uniform-pressure torque (see report)")
def test_spin_torque_is_uniform_pressure_value():
    cfg, torque = spin_torque("paper")
    w, l, _ = cfg.box_size
    expected = cfg.material.mu_s * cfg.material.mass * GRAVITY * uniform_mean_distance(w, l)
    assert torque == pytest.approx(expected, rel=0.10)


def test_spin_torque_on_corner_feet_and_tau_reading():
    # params.py reads tau as a fraction of mu_s m g R, R the largest distance from the centre of
    # friction to the support outline: four corner feet put all support at distance R_feet.
    cfg, torque = spin_torque("rubber", omega=2.0)  # fast enough that soft friction saturates
    r_feet = float(np.hypot(*cfg.support_points().T).max())
    r_box = math.hypot(cfg.box_size[0] / 2, cfg.box_size[1] / 2)
    full = cfg.material.mu_s * cfg.material.mass * GRAVITY
    assert torque / (full * r_feet) == pytest.approx(1.0, rel=0.10)  # tau ~ 1 against the feet's outline
    assert torque / (full * r_box) == pytest.approx(r_feet / r_box, rel=0.10)

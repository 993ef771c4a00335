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
        act.set_to_velocity(kv=50.0)  # N m s: stiff enough to hold 0.1 rad/s within 1%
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


def support_loads(sim):
    """Normal force (N) each support sphere/foot carries, in the order of the support geoms."""
    model, data = sim.model, sim.data
    ids = [g for g in range(model.ngeom) if model.geom(g).name.startswith("support")]
    loads, f6 = dict.fromkeys(ids, 0.0), np.zeros(6)
    for i in range(data.ncon):
        c = data.contact[i]
        g = int(c.geom1) if int(c.geom1) in loads else int(c.geom2)
        if g in loads:
            mujoco.mj_contactForce(model, data, i, f6)
            loads[g] += f6[0]
    return np.array([loads[g] for g in ids])


def spin_torque(material, support=None, omega=0.1):
    """Mean torque (N m) a velocity servo needs to spin the box in place at omega (rad/s), and the
    mean normal force (N) on each support over the same steps.

    Quasi-static: 0.1 rad/s moves the box's corners at 9 mm/s, the slide test's 1 cm/s.
    """
    cfg, sim, _ = make_sim(material, support, spin_servo=True)
    sim.data.ctrl[0] = omega
    torques, loads = [], []
    for _ in range(400):
        sim.step()
        torques.append(sim.data.actuator_force[0])
        loads.append(support_loads(sim))
    assert sim.data.qvel[sim.box_dof + 3] == pytest.approx(omega, rel=0.05)
    return cfg, float(np.mean(torques[200:])), np.mean(loads[200:], axis=0)


def test_spin_torque_is_uniform_pressure_value():
    cfg, torque, loads = spin_torque("paper")
    w, l, _ = cfg.box_size
    full = cfg.material.mu_s * cfg.material.mass * GRAVITY
    # Uniform pressure: every sphere carries its share of the weight while it slides (the stiff
    # default contacts put 93% spread on the loads here and 1.24 x on the torque).
    assert loads.sum() == pytest.approx(cfg.material.mass * GRAVITY, rel=0.01)
    assert np.std(loads) / np.mean(loads) < 0.15
    assert torque == pytest.approx(full * uniform_mean_distance(w, l), rel=0.10)
    # params.py's reading of tau: uniform pressure on the 0.10 x 0.15 m box is about 0.54 of mu_s m g R.
    r_box = math.hypot(w / 2, l / 2)
    assert uniform_mean_distance(w, l) / r_box == pytest.approx(0.54, abs=0.005)
    assert torque / (full * r_box) == pytest.approx(0.54, rel=0.10)


def test_spin_torque_on_corner_feet_and_tau_reading():
    # params.py reads tau as a fraction of mu_s m g R, R the largest distance from the centre of
    # friction to the support outline: four corner feet put all support at distance R_feet.
    cfg, torque, loads = spin_torque("rubber")
    r_feet = float(np.hypot(*cfg.support_points().T).max())
    r_box = math.hypot(cfg.box_size[0] / 2, cfg.box_size[1] / 2)
    full = cfg.material.mu_s * cfg.material.mass * GRAVITY
    assert loads == pytest.approx(np.full(4, cfg.material.mass * GRAVITY / 4), rel=0.02)
    assert torque / (full * r_feet) == pytest.approx(1.0, rel=0.10)  # tau ~ 1 against the feet's outline
    assert torque / (full * r_box) == pytest.approx(r_feet / r_box, rel=0.10)

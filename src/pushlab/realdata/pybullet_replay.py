"""Replay MIT push dataset pushes in PyBullet (a second engine beside the MuJoCo world).

The same object, support and tip as `pushlab.realdata.mit_replay` builds in MuJoCo:

- the object: the outline extruded to `mit_replay.BOX_HEIGHT` (one box shape for a box, else one
  convex hull prism per piece of `Polygon.convex_parts`), steel mass (`mit_replay.steel_mass`) at the
  outline's centroid with the extruded outline's inertia, on planar joints (x, y, z slides and a yaw
  hinge: no tilt, as in the MuJoCo world);
- its support: the MuJoCo world's grid spheres (`SceneConfig.support_points`, `mit_replay.GRID_N`
  a side, radius `scene.SUPPORT_RADIUS`), each its own massless-ish link fixed to the object so it
  carries its own friction; only the spheres touch the floor, the prisms touch only the tip;
- the tip: a vertical cylinder of the dataset's radius at `pusher.PUSH_HEIGHT`, on two world slide
  joints of TIP_MASS each whose positions and velocities are written every step (as the MuJoCo world's
  kinematic tip: the object's reaction cannot deflect it, the solver sees the tip's true velocity).

Contact settings (PyBullet 3.2, documented because they are what differs from MuJoCo): time step
TIME_STEP (s, Bullet's default) with SOLVER_ITERATIONS iterations of Bullet's sequential-impulse (PGS)
solver; friction is Bullet's implicit cone (`enableConeFriction=1`: two orthogonal friction directions
per contact point whose combined impulse is clamped to the circle, not a pyramid); friction anchors off
(Bullet's default: a contact's friction point is re-made each step); the combined friction of two
bodies is the product of their lateral frictions, so the object's links have friction 1, the floor
mu_s and the tip mu_p; one contact point per sphere-floor pair and per tip-side contact; no rolling
or spinning friction; every link's linear and angular damping is 0 and the planar joints' default
motors are switched off (force 0), so only contacts resist motion. The floor's contact stiffness and
damping (SUPPORT_STIFFNESS N/m, SUPPORT_DAMPING N s/m; only the spheres touch it) make the supports
soft like the MuJoCo world's, so each sphere carries an even share of the weight (an untilting object
sinks alike on every sphere). PGS does not converge on these many-contact pushes: the turn of an
off-centre push changes with the time step by tens of per cent (and a mirrored push turns by up to a
degree more or less), so the step is part of the engine's answer; the default step is the one measured.

Each push runs as in `mit_replay.replay_at_origin`: object at rest at the origin, tip BACK_OFF
behind, the stroke at the files' speed, then SETTLE s with the tip stopped.
"""

from __future__ import annotations

import numpy as np

from pushlab.errors import PushlabError
from pushlab.geometry import Polygon
from pushlab.realdata.mit_replay import BOX_HEIGHT, GRID_N, MU_S_STEEL_ABS, replay_at_origin, steel_mass

TIME_STEP = 1.0 / 240.0  # s, Bullet's default
SOLVER_ITERATIONS = 50
TIP_MASS = 5.0  # kg of each tip slide link: heavy against the object, so a contact barely slows it in a step
TIP_LENGTH = 0.02  # m, the tip cylinder's length (centred at PUSH_HEIGHT, clear of the floor)
SUPPORT_STIFFNESS = 2.0e4  # N/m per support sphere
SUPPORT_DAMPING = 50.0  # N s/m per support sphere
SETTLE = 0.3  # s after the stroke
COMPOUND_MAX = 16  # shapes in one PyBullet compound collision shape
TABLE_GROUP, PUSH_GROUP = 1, 2  # collision groups: floor and supports; object hull and tip
LINK_MASS = 1e-4  # kg of each joint link and support sphere (Bullet's multibody needs a mass per link)


def _object(p, shape: Polygon, mass: float) -> int:
    """The object multibody at rest at the origin (see the module docstring); returns its body id."""
    from pushlab.world.materials import Material
    from pushlab.world.scene import SUPPORT_RADIUS, SceneConfig

    h = BOX_HEIGHT
    config = SceneConfig.make(Material("replay", mass, 1.0, 1.0, "grid"), (shape.width, shape.length, h), "grid",
                              GRID_N, shape=shape, mass=mass)
    supports = config.support_points()
    # Fixed child links of the object (link 3): its hull (the box, or one convex prism per piece) and its
    # supports, COMPOUND_MAX spheres a link (PyBullet's limit on a compound's shapes). Hull links touch only
    # the tip, support links only the floor (collision groups, as the MuJoCo world's contype bits).
    if shape.is_box:
        hulls = [p.createCollisionShape(p.GEOM_BOX, halfExtents=[shape.width / 2, shape.length / 2, h / 2],
                                        collisionFramePosition=[0, 0, h / 2])]
    else:
        hulls = [p.createCollisionShape(p.GEOM_MESH, vertices=np.concatenate(
            [np.column_stack([q, np.zeros(len(q))]), np.column_stack([q, np.full(len(q), h)])]).tolist())
            for q in shape.convex_parts()]
    groups = [supports[i:i + COMPOUND_MAX] for i in range(0, len(supports), COMPOUND_MAX)]
    feet = [p.createCollisionShapeArray([p.GEOM_SPHERE] * len(g), radii=[SUPPORT_RADIUS] * len(g),
                                        collisionFramePositions=[[float(x), float(y), SUPPORT_RADIUS] for x, y in g])
            for g in groups]
    ixx, iyy, _ = shape.second_moments / shape.area
    cx, cy = (float(v) for v in shape.centroid)
    # Links: 0 slide x, 1 slide y, 2 slide z, 3 yaw (the object's mass), 4.. its hulls, then its supports.
    k = len(hulls) + len(feet)
    n = 4 + k
    body = p.createMultiBody(baseMass=0, basePosition=[0, 0, 0], linkMasses=[LINK_MASS] * 3 + [mass] + [LINK_MASS] * k,
                             linkCollisionShapeIndices=[-1, -1, -1, -1, *hulls, *feet], linkVisualShapeIndices=[-1] * n,
                             linkPositions=[[0, 0, 0]] * n, linkOrientations=[[0, 0, 0, 1]] * n,
                             linkInertialFramePositions=[[0, 0, 0]] * 3 + [[cx, cy, h / 2]] + [[0, 0, 0]] * k,
                             linkInertialFrameOrientations=[[0, 0, 0, 1]] * n,
                             linkParentIndices=[0, 1, 2, 3] + [4] * k,
                             linkJointTypes=[p.JOINT_PRISMATIC] * 3 + [p.JOINT_REVOLUTE] + [p.JOINT_FIXED] * k,
                             linkJointAxis=[[1, 0, 0], [0, 1, 0], [0, 0, 1]] + [[0, 0, 1]] * (1 + k))
    for link in range(4, n):
        bits = PUSH_GROUP if link < 4 + len(hulls) else TABLE_GROUP
        p.setCollisionFilterGroupMask(body, link, bits, bits)
    p.changeDynamics(body, 3, localInertiaDiagonal=[mass * (ixx + h * h / 12), mass * (iyy + h * h / 12),
                                                    mass * (ixx + iyy)])
    p.setJointMotorControlArray(body, [0, 1, 2, 3], p.VELOCITY_CONTROL, forces=[0.0] * 4)  # no default motors
    for link in range(-1, n):
        p.changeDynamics(body, link, linearDamping=0.0, angularDamping=0.0, jointDamping=0.0, lateralFriction=1.0,
                         spinningFriction=0.0, rollingFriction=0.0)
    return body


def _tip(p, tip_radius: float, mu_p: float) -> int:
    """The tip multibody: a cylinder on world x and y slides (links 0, 1) at pusher.PUSH_HEIGHT."""
    from pushlab.world.pusher import PUSH_HEIGHT

    cyl = p.createCollisionShape(p.GEOM_CYLINDER, radius=tip_radius, height=TIP_LENGTH)
    body = p.createMultiBody(baseMass=0, basePosition=[0, 0, PUSH_HEIGHT], linkMasses=[TIP_MASS] * 2,
                             linkCollisionShapeIndices=[-1, cyl], linkVisualShapeIndices=[-1, -1],
                             linkPositions=[[0, 0, 0]] * 2, linkOrientations=[[0, 0, 0, 1]] * 2,
                             linkInertialFramePositions=[[0, 0, 0]] * 2,
                             linkInertialFrameOrientations=[[0, 0, 0, 1]] * 2, linkParentIndices=[0, 1],
                             linkJointTypes=[p.JOINT_PRISMATIC] * 2, linkJointAxis=[[1, 0, 0], [0, 1, 0]])
    p.changeDynamics(body, 1, lateralFriction=float(mu_p), spinningFriction=0.0, rollingFriction=0.0)
    p.setCollisionFilterGroupMask(body, 1, PUSH_GROUP, PUSH_GROUP)
    return body


def _connect():
    """A DIRECT PyBullet client; its C library prints `argv[0]=` on stdout when it connects (which would break
    `--json`), so file descriptor 1 points at /dev/null meanwhile."""
    import os
    import sys

    import pybullet
    from pybullet_utils.bullet_client import BulletClient

    sys.stdout.flush()
    saved, null = os.dup(1), os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(null, 1)
        return BulletClient(connection_mode=pybullet.DIRECT)
    finally:
        os.dup2(saved, 1)
        os.close(saved)
        os.close(null)


def replay(outline, init_poses, starts, directions, distances, speed: float, mu_p: float = 0.25,
           tip_radius: float = 0.00475, mu_s: float = MU_S_STEEL_ABS, progress=None) -> np.ndarray:
    """Final poses (N, 3) (world frame, m, rad) of N pushes simulated in PyBullet.

    The arguments are `pushlab.realdata.mit_replay.replay`'s: outline (V, 2) simple polygon (object frame,
    m); init_poses (N, 3); starts (N, 2) tip centres clear of the outline; directions (N,) rad; distances
    (N,) m; speed (m/s); mu_p, mu_s friction coefficients; tip_radius (m).
    """
    if not (np.isfinite(speed) and speed > 0):
        raise PushlabError(f"the stroke speed must be a positive number of m/s, got {speed}")
    shape = Polygon(np.asarray(outline, float), name="replayed")
    mass = steel_mass(shape)
    p = _connect()
    try:
        p.setGravity(0, 0, -9.81)
        p.setPhysicsEngineParameter(fixedTimeStep=TIME_STEP, numSolverIterations=SOLVER_ITERATIONS,
                                    enableConeFriction=1, deterministicOverlappingPairs=1)
        floor = p.createMultiBody(baseMass=0, baseCollisionShapeIndex=p.createCollisionShape(p.GEOM_PLANE))
        p.changeDynamics(floor, -1, lateralFriction=float(mu_s), spinningFriction=0.0, rollingFriction=0.0,
                         contactStiffness=SUPPORT_STIFFNESS, contactDamping=SUPPORT_DAMPING)
        p.setCollisionFilterGroupMask(floor, -1, TABLE_GROUP, TABLE_GROUP)
        body = _object(p, shape, mass)
        tip = _tip(p, tip_radius, mu_p)
        state = p.saveState()
        settle = int(round(SETTLE / TIME_STEP))

        def push_one(theta0, start, direction, length):
            p.restoreState(state)
            p.resetJointState(body, 3, theta0)
            u = np.array([np.cos(direction), np.sin(direction)])

            def hold(at, velocity):  # the tip's slides written every step: a perfect position controller
                for j in (0, 1):
                    p.resetJointState(tip, j, float(at[j]), float(velocity[j]))
                p.stepSimulation()

            for _ in range(settle):  # the supports sink to their rest under the weight
                hold(start, (0.0, 0.0))
            steps = int(round(length / speed / TIME_STEP))
            for i in range(1, steps + 1):
                hold(np.asarray(start) + (length * i / steps) * u, speed * u)
            end = np.asarray(start) + length * u
            for _ in range(settle):
                hold(end, (0.0, 0.0))
            x, y, _, th = (s[0] for s in p.getJointStates(body, [0, 1, 2, 3]))
            return x, y, th

        return replay_at_origin(push_one, init_poses, starts, directions, distances, progress=progress)
    finally:
        p.disconnect()

"""The Franka Panda of mujoco-menagerie, mounted at the table edge with a fixed push point.

Frames: the world frame of the scene (m, rad), z up, table top at `table_top_z`.
The arm's base (link0) stands on the table edge at `base_pos`, turned by `base_yaw`
about world z. Fingers are closed and hold a short vertical stylus (a capsule of
the pusher-tip radius) that sticks out below the fingertips: its lower end is the
push point (thesis 3.3.1, the PR2's knuckle), so the hand and fingers stay above
a box of ordinary height while the stylus pushes at its mid height.

The push-point site `panda/push_point` has its own frame: x = the hand's x (the
direction the arm pushes in), z = up when the hand points down, origin on the
stylus axis. A push at yaw `psi` wants that frame at Rz(psi) in the world.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import mujoco
import numpy as np

from pushlab.errors import PushlabError

PREFIX = "panda/"
ARM_JOINTS = tuple(f"{PREFIX}joint{i}" for i in range(1, 8))
FINGER_JOINTS = (f"{PREFIX}finger_joint1", f"{PREFIX}finger_joint2")
ARM_ACTUATORS = tuple(f"{PREFIX}actuator{i}" for i in range(1, 8))
GRIPPER_ACTUATOR = f"{PREFIX}actuator8"
PUSH_SITE = f"{PREFIX}push_point"
STYLUS_GEOM = f"{PREFIX}stylus"

# Collision bits of the arm's geoms: the scene's table (1) and box/pusher (2) bits.
ARM_BITS = 1 | 2

# Hand frame: the fingertips end 0.1115 m below the hand origin along the hand's z.
_FINGERTIP_Z = 0.1115


@dataclass(frozen=True)
class PandaMount:
    """Where the arm stands and how its push point is made (m, rad, world frame).

    base_pos: link0 origin; base_yaw: rotation of the base about world z.
    stylus_radius: radius of the push-point capsule (the pusher-tip radius).
    stylus_length: how far the push point lies below the fingertips.
    """

    base_pos: tuple[float, float, float] = (0.15, -0.50, 0.0)
    base_yaw: float = np.pi / 2
    stylus_radius: float = 0.005
    stylus_length: float = 0.06

    def __post_init__(self):
        if len(self.base_pos) != 3 or not all(np.isfinite(self.base_pos)):
            raise PushlabError(f"panda base_pos must be 3 finite numbers (m), got {self.base_pos}")
        if not 0.001 <= self.stylus_radius <= 0.03:
            raise PushlabError(f"stylus_radius must be in [0.001, 0.03] m, got {self.stylus_radius}")
        if not 0.02 <= self.stylus_length <= 0.15:
            raise PushlabError(f"stylus_length must be in [0.02, 0.15] m, got {self.stylus_length}")


def load_panda_spec() -> mujoco.MjSpec:
    """The menagerie's Panda as an editable MjSpec; a missing model is one clear PushlabError.

    The package looks under MENAGERIE_ROOT when set (here: ../shared/menagerie), else
    downloads into its cache.
    """
    import mujoco_menagerie

    try:
        robot = mujoco_menagerie.get("franka_emika_panda")
        # `load` compiles the entry point: the check that the model really is there and whole.
        mujoco_menagerie.load("franka_emika_panda", "panda")
        return robot.spec("panda")
    except (mujoco_menagerie.MenagerieError, OSError, ValueError) as err:
        root = os.environ.get("MENAGERIE_ROOT")
        where = f"MENAGERIE_ROOT={root}" if root else "the menagerie cache (no MENAGERIE_ROOT set)"
        raise PushlabError(
            f"the Franka Panda model (mujoco-menagerie 'franka_emika_panda') is missing from {where}: "
            f"set MENAGERIE_ROOT to a folder holding franka_emika_panda/ (e.g. ../shared/menagerie) "
            f"or run `python -m mujoco_menagerie` on a machine with internet ({type(err).__name__}: {err})"
        ) from None


def _yaw_quat(yaw: float) -> list[float]:
    return [float(np.cos(yaw / 2)), 0.0, 0.0, float(np.sin(yaw / 2))]


def add_panda(spec: mujoco.MjSpec, mount: PandaMount | None = None) -> mujoco.MjSpec:
    """Attach the Panda with its stylus to `spec` (in place, names prefixed 'panda/'); returns `spec`.

    The arm's bodies get gravity compensation (as the real arm's controller gives), the
    fingers are closed, and the push-point site and stylus geom are added to the hand.
    """
    mount = mount or PandaMount()
    arm = load_panda_spec()
    for key in list(arm.keys):
        arm.delete(key)
    arm.option.integrator = spec.option.integrator  # the scene's choice wins, without a warning
    for body in arm.bodies:
        body.gravcomp = 1.0
    for geom in arm.geoms:  # every collision geom of the arm meets the table and the box
        if geom.contype or geom.conaffinity:
            geom.contype = geom.conaffinity = ARM_BITS
    hand = arm.body("hand")
    tip_z = _FINGERTIP_Z + mount.stylus_length
    # The stylus runs from inside the closed fingertips down to the push point (hand frame).
    half = 0.5 * (mount.stylus_length + 0.02)
    hand.add_geom(
        name="stylus",
        type=mujoco.mjtGeom.mjGEOM_CAPSULE,
        size=[mount.stylus_radius, half, 0.0],
        pos=[0.0, 0.0, tip_z - half],
        rgba=[0.9, 0.3, 0.1, 1.0],
        mass=0.01,
        group=2,  # drawn like the arm's visual meshes; the laser scanner sees group 0 only
    )
    stylus = arm.geom("stylus")
    stylus.contype = stylus.conaffinity = ARM_BITS
    stylus.condim = 3
    # Site frame = hand frame turned by pi about x: x forward (push direction), z up.
    hand.add_site(name="push_point", pos=[0.0, 0.0, tip_z], quat=[0.0, 1.0, 0.0, 0.0], size=[0.004, 0, 0])
    frame = spec.worldbody.add_frame(pos=list(mount.base_pos), quat=_yaw_quat(mount.base_yaw))
    spec.attach(arm, prefix=PREFIX, frame=frame)
    return spec


@dataclass
class ArmIndex:
    """Indices of the arm in a compiled model that holds it (see `add_panda`)."""

    qpos: np.ndarray  # (7,) qpos addresses of joint1..7
    dof: np.ndarray  # (7,) dof addresses of joint1..7
    finger_qpos: np.ndarray  # (2,)
    actuators: np.ndarray  # (7,) actuator ids of joint1..7
    gripper: int  # gripper actuator id
    lower: np.ndarray  # (7,) joint lower limits (rad)
    upper: np.ndarray  # (7,) joint upper limits (rad)
    kp: np.ndarray  # (7,) actuator position gains (N m / rad)
    site: int  # push-point site id
    stylus: int  # stylus geom id
    geoms: np.ndarray  # ids of every collidable geom on the arm (stylus included)
    bodies: np.ndarray  # ids of the arm's bodies

    @classmethod
    def of(cls, model: mujoco.MjModel) -> ArmIndex:
        try:
            jids = [model.joint(n).id for n in ARM_JOINTS]
            fids = [model.joint(n).id for n in FINGER_JOINTS]
            acts = [model.actuator(n).id for n in ARM_ACTUATORS]
            grip = model.actuator(GRIPPER_ACTUATOR).id
            site = model.site(PUSH_SITE).id
            stylus = model.geom(STYLUS_GEOM).id
            root = model.body(f"{PREFIX}link0").id
        except KeyError as err:
            raise PushlabError(f"the model holds no Panda added by add_panda ({err})") from None
        bodies = np.array([b for b in range(model.nbody) if _descends(model, b, root)])
        geoms = np.array([
            g for g in range(model.ngeom)
            if model.geom_bodyid[g] in set(bodies) and (model.geom_contype[g] or model.geom_conaffinity[g])
        ])
        return cls(
            qpos=np.array([model.jnt_qposadr[j] for j in jids]),
            dof=np.array([model.jnt_dofadr[j] for j in jids]),
            finger_qpos=np.array([model.jnt_qposadr[j] for j in fids]),
            actuators=np.array(acts),
            gripper=grip,
            lower=model.jnt_range[jids, 0].copy(),
            upper=model.jnt_range[jids, 1].copy(),
            kp=model.actuator_gainprm[acts, 0].copy(),
            site=site,
            stylus=stylus,
            geoms=geoms,
            bodies=bodies,
        )


def _descends(model: mujoco.MjModel, body: int, root: int) -> bool:
    while body > 0:
        if body == root:
            return True
        body = model.body_parentid[body]
    return False


# A folded pose, arm drawn back over its base: out of the scanner's view (rad, joint1..7).
RETRACT_Q = np.array([0.0, -1.76, 0.0, -2.6, 0.0, 1.2, 0.785])

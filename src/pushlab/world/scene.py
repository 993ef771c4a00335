"""The MuJoCo scene, built in code as an `mujoco.MjSpec`: a wooden table and the box.

Frames and units: world frame z up, the table top is the plane z = 0, metres and
radians. The box body's frame sits on the table at the centre of its footprint,
so its planar pose (x, y, theta) is the `pushlab.geometry.Pose` of the box.

Pushers (the kinematic tip in `pusher.py`, the Panda arm) attach their own bodies
to the returned spec before `compile_scene` compiles it. Collision bits:

- ``TABLE_BITS`` (1): the table and the box's support spheres/feet. The box
  touches the table only through its support, so its pressure distribution is
  what the support pattern says.
- ``PUSH_BITS`` (2): the box hull and every pusher geom. A pusher geom with
  contype = conaffinity = PUSH_BITS touches the box and not the table; give it
  TABLE_BITS | PUSH_BITS to touch the table too. The box hull has the higher
  friction priority, so every pusher-box contact uses the material's mu_p.

Support patterns (thesis 4.3.1): ``grid`` puts n x n small spheres at the centres
of equal cells of the footprint (uniform pressure; flat paper/acrylic/cotton
bottoms); ``feet`` puts four spheres at the corners, inset by their radius (the
rubber feet). The box moves on planar joints (x, y, z slides, yaw hinge; no
tilt), so the solver shares its weight equally among the support contacts. The
centre of friction (5.2.1) is moved to ``cof_offset`` (object frame, m) by giving
the supports friction weights: mu_i = mu_s (1 + a . r_i), a chosen so that the
friction-weighted centroid sum(mu_i r_i) / sum(mu_i) is the offset while the mean
of mu_i stays mu_s (a rougher patch on one side of the bottom).

Support contact softness (``SUPPORT_SOLREF``, ``SUPPORT_SOLIMP``; they win over the
table's because the supports have the higher friction priority). In MuJoCo's soft
elliptic cone a sliding contact's normal force grows with its own slip speed (the
cone's middle zone adds mu |tangential jar| ~ mu b |v_slip| to the normal residual
k |penetration|). With MuJoCo's default stiff contacts the penetration term is tiny,
so while the box spun the fast outer spheres took nearly all the weight (per-sphere
load spread 170% of the mean at 0.5 rad/s, 93% at 0.1 rad/s; spin torque 1.43 x the
uniform-pressure value) and a push off the centre turned the box a third of what
quasi-static theory says. A softer normal (impedance 0.3 instead of 0.9-0.95; time
constant 70 ms for the grid, 20 ms for the feet, which carry 9 x the load each) makes
the penetration term dominate, and as the box cannot tilt every support penetrates
alike, so each carries m g / n as a uniform pressure (or four equal feet) should.
Measured (tests/world/test_physics.py): at 0.1 rad/s load spread 8%, spin torque
1.02 x uniform pressure, feet 1.00 x; steady slide force mu m g within 1.1%. An
offset push (4 cm from x = -0.05 at y = 0.02, paper) now turns the box 0.16 rad,
the uniform-pressure limit-surface model 0.21 (the stiff contacts gave 0.04); with
feet 0.10 rad against 0.10. The box sinks about 1 mm (grid) / 0.7 mm (feet) into
the table; under a steady force below mu m g it creeps at < 0.25 mm/s (grid),
< 1 mm/s (feet).
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from pushlab.errors import PushlabError
from pushlab.world.materials import Material, get_material

TABLE_BITS = 1
PUSH_BITS = 2

TIMESTEP = 0.002  # s
TABLE_HALF = (0.6, 0.6, 0.02)  # m, half sizes of the table slab
TABLE_CENTRE = (0.1, 0.0)  # m, the table's centre in the world (x, y)
SUPPORT_RADIUS = 0.003  # m, radius of each support sphere
FOOT_RADIUS = 0.005  # m, radius of each corner foot
# Soft support contacts (see the module docstring), per support pattern: solref = (time
# constant s, damping ratio); solimp = impedance 0.3 at every penetration (dmin = dmax).
SUPPORT_SOLREF = {"grid": (0.07, 1.0), "feet": (0.02, 1.0)}
SUPPORT_SOLIMP = (0.3, 0.3, 0.001, 0.5, 2.0)
DEFAULT_BOX_SIZE = (0.10, 0.15, 0.07)  # m: width (object x), length (object y), height
SUPPORTS = ("grid", "feet")


@dataclass(frozen=True)
class SceneConfig:
    """What the scene is made of. Sizes in m, cof_offset in the object frame (m)."""

    material: Material
    box_size: tuple[float, float, float] = DEFAULT_BOX_SIZE
    support: str = "grid"
    grid_n: int = 6
    cof_offset: tuple[float, float] = (0.0, 0.0)

    @classmethod
    def make(cls, material="paper", box_size=DEFAULT_BOX_SIZE, support=None, grid_n=6, cof_offset=(0.0, 0.0)):
        """Validate the inputs; `support=None` picks the material's own (feet for rubber, grid otherwise)."""
        mat = material if isinstance(material, Material) else get_material(material)
        support = mat.support if support is None else support
        if support not in SUPPORTS:
            raise PushlabError(f"unknown support {support!r}: allowed {', '.join(SUPPORTS)}")
        size = tuple(float(v) for v in box_size)
        if len(size) != 3 or not all(np.isfinite(size)) or min(size) <= 0.02 or max(size) > 0.5:
            raise PushlabError(f"box size must be three sides in (0.02, 0.5] m, got {box_size}")
        if int(grid_n) != grid_n or grid_n < 5 or grid_n > 20:
            raise PushlabError(f"grid_n must be an integer in [5, 20], got {grid_n}")
        off = tuple(float(v) for v in cof_offset)
        if len(off) != 2 or abs(off[0]) > size[0] / 4 or abs(off[1]) > size[1] / 4:
            raise PushlabError(f"cof_offset must be within a quarter of the box sides, got {cof_offset}")
        return cls(mat, size, support, int(grid_n), off)

    def support_points(self) -> np.ndarray:
        """Object-frame (x, y) of the support contact centres (m), shape (n, 2)."""
        w, l, _ = self.box_size
        if self.support == "feet":
            hx, hy = w / 2 - FOOT_RADIUS, l / 2 - FOOT_RADIUS
            return np.array([[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]])
        n = self.grid_n
        xs = (np.arange(n) + 0.5) / n * w - w / 2
        ys = (np.arange(n) + 0.5) / n * l - l / 2
        gx, gy = np.meshgrid(xs, ys, indexing="ij")
        return np.stack([gx.ravel(), gy.ravel()], axis=1)


    def support_friction(self) -> np.ndarray:
        """Friction coefficient of each support contact, shape (n,): mean mu_s, centroid at cof_offset."""
        pts = self.support_points()
        second = pts.T @ pts  # sum of r r^T (m^2); the points are centred on the origin
        a = len(pts) * np.linalg.solve(second, np.asarray(self.cof_offset, float))
        weights = 1.0 + pts @ a
        if np.any(weights <= 0.05):
            raise PushlabError(f"cof_offset {self.cof_offset} needs a negative friction on some support")
        return self.material.mu_s * weights

    def centre_of_friction(self) -> np.ndarray:
        """The friction-weighted centroid of the support (object frame, m), equal to cof_offset."""
        mu = self.support_friction()
        return mu @ self.support_points() / mu.sum()


def build_scene(config: SceneConfig) -> mujoco.MjSpec:
    """The table and the box as an uncompiled MjSpec; pushers attach to it, then `compile_scene`."""
    spec = mujoco.MjSpec()
    spec.modelname = "pushlab"
    opt = spec.option
    opt.timestep = TIMESTEP
    opt.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    opt.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    opt.impratio = 10.0  # stiffer friction than normal force: little creep under static friction
    opt.iterations = 50
    spec.visual.global_.offwidth = 640
    spec.visual.global_.offheight = 480

    world = spec.worldbody
    world.add_light(pos=[0.1, 0.0, 1.5], dir=[0, 0, -1])
    world.add_camera(name="overview", pos=[-0.45, -0.55, 0.6], xyaxes=[0.77, -0.64, 0, 0.35, 0.42, 0.84])
    table = world.add_geom(name="table", type=mujoco.mjtGeom.mjGEOM_BOX, size=list(TABLE_HALF),
                           pos=[TABLE_CENTRE[0], TABLE_CENTRE[1], -TABLE_HALF[2]], rgba=[0.55, 0.38, 0.22, 1])
    table.contype, table.conaffinity = TABLE_BITS, TABLE_BITS

    w, l, h = config.box_size
    mat = config.material
    box = world.add_body(name="box", pos=[0, 0, 0])
    # Planar joints (x, y, z slides and a yaw hinge), no tilt: with a free joint the box
    # rocks on its stiff support contacts while spinning and its weight gathers on a few
    # spheres, which is not the uniform pressure the support is meant to model. The z
    # slide keeps the weight on the contacts, so friction still follows the normal force.
    for axis, name in (((1, 0, 0), "box_x"), ((0, 1, 0), "box_y"), ((0, 0, 1), "box_z")):
        box.add_joint(name=name, type=mujoco.mjtJoint.mjJNT_SLIDE, axis=list(axis))
    box.add_joint(name="box_yaw", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, 0, 1])
    # Explicit inertia: a solid box of the material's mass.
    box.explicitinertial = True
    box.mass = mat.mass
    box.ipos = [0.0, 0.0, h / 2]
    box.inertia = [mat.mass / 12 * (l * l + h * h), mat.mass / 12 * (w * w + h * h), mat.mass / 12 * (w * w + l * l)]
    hull = box.add_geom(name="box_hull", type=mujoco.mjtGeom.mjGEOM_BOX, size=[w / 2, l / 2, h / 2],
                        pos=[0, 0, h / 2], rgba=[0.85, 0.75, 0.55, 1], mass=0)
    hull.contype, hull.conaffinity = PUSH_BITS, PUSH_BITS
    hull.friction = [mat.mu_p, 0.0, 0.0]
    hull.condim = 3
    hull.priority = 2
    radius = FOOT_RADIUS if config.support == "feet" else SUPPORT_RADIUS
    for i, ((x, y), mu) in enumerate(zip(config.support_points(), config.support_friction(), strict=True)):
        s = box.add_geom(name=f"support{i}", type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[radius, 0, 0],
                         pos=[x, y, radius], rgba=[0.2, 0.2, 0.2, 1], mass=0, group=3)
        s.contype, s.conaffinity = TABLE_BITS, 0
        s.friction = [float(mu), 0.0, 0.0]
        s.condim = 3
        s.priority = 1  # the support's friction and softness, not the table's, set the contact
        s.solref = list(SUPPORT_SOLREF[config.support])
        s.solimp = list(SUPPORT_SOLIMP)
    # A visible mark on the laser scanner's mount (see scanner.py); no collisions.
    return spec


def compile_scene(spec: mujoco.MjSpec) -> tuple[mujoco.MjModel, mujoco.MjData]:
    """Compile the spec; the box starts at rest on the table at the origin."""
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    return model, data

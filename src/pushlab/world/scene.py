"""The MuJoCo scene, built in code as an `mujoco.MjSpec`: a wooden table and the object (the "box").

Frames and units: world frame z up, the table top is the plane z = 0, metres and
radians. The box body's frame sits on the table at the origin of its outline's
object frame (the centre of the thesis's box), so its planar pose (x, y, theta) is
the `pushlab.geometry.Pose` of the object.

Any outline (a `pushlab.geometry.Polygon`, convex or not) is extruded to the height:
the box itself is one box geom; any other outline is one convex mesh prism per piece
of its convex decomposition (`Polygon.convex_parts`), so a tip in a concavity meets
the concave edge. Mass, unless given, is the material's areal density (the thesis
box's mass over its 0.10 x 0.15 m footprint) times the outline's area; the inertia is
the extruded outline's.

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
of equal cells of the footprint's bounding box, keeping those inside the outline
(uniform pressure; flat paper/acrylic/cotton bottoms); ``feet`` puts four spheres
at the corners, inset by their radius (the rubber feet); for another outline, at
its extreme points towards the four diagonals, moved inward until the foot lies
inside. The box moves on planar joints (x, y, z slides, yaw hinge; no
tilt), so the solver shares its weight equally among the support contacts. The
centre of friction (5.2.1) is moved to the outline's area centroid plus ``cof_offset``
(object frame, m) by giving the supports friction weights: mu_i = mu_s (1 + a . (r_i - r_mean)),
a chosen so that the friction-weighted centroid sum(mu_i r_i) / sum(mu_i) is that point
while the mean of mu_i stays mu_s (a rougher patch on one side of the bottom).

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

from dataclasses import dataclass, field

import mujoco
import numpy as np

from pushlab.errors import PushlabError
from pushlab.geometry import Polygon
from pushlab.world.materials import Material, get_material

TABLE_BITS = 1
PUSH_BITS = 2

TIMESTEP = 0.002  # s
TABLE_HALF = (0.6, 0.6, 0.02)  # m, half sizes of the table slab
TABLE_CENTRE = (0.1, 0.0)  # m, the table's centre in the world (x, y)
TABLE_TOP = (TABLE_CENTRE[0] - TABLE_HALF[0], TABLE_CENTRE[0] + TABLE_HALF[0],
             TABLE_CENTRE[1] - TABLE_HALF[1], TABLE_CENTRE[1] + TABLE_HALF[1])  # m: the top's x min, max, y min, max
SUPPORT_RADIUS = 0.003  # m, radius of each support sphere
FOOT_RADIUS = 0.005  # m, radius of each corner foot
# Soft support contacts (see the module docstring), per support pattern: solref = (time
# constant s, damping ratio); solimp = impedance 0.3 at every penetration (dmin = dmax).
SUPPORT_SOLREF = {"grid": (0.07, 1.0), "feet": (0.02, 1.0)}
SUPPORT_SOLIMP = (0.3, 0.3, 0.001, 0.5, 2.0)
DEFAULT_BOX_SIZE = (0.10, 0.15, 0.07)  # m: width (object x), length (object y), height
SUPPORTS = ("grid", "feet")


def areal_density(material: Material) -> float:
    """kg/m^2: the thesis box's mass (Table 4.1) over its footprint (DEFAULT_BOX_SIZE)."""
    return material.mass / (DEFAULT_BOX_SIZE[0] * DEFAULT_BOX_SIZE[1])


@dataclass(frozen=True)
class SceneConfig:
    """What the scene is made of. box_size: the outline's extents along the object's x and y and the height
    (m); footprint: the outline (object frame, m); mass (kg); cof_offset: the centre of friction from the
    outline's area centroid (object frame, m)."""

    material: Material
    box_size: tuple[float, float, float] = DEFAULT_BOX_SIZE
    support: str = "grid"
    grid_n: int = 6
    cof_offset: tuple[float, float] = (0.0, 0.0)
    footprint: Polygon = field(default_factory=lambda: Polygon.box(*DEFAULT_BOX_SIZE[:2]), compare=False)
    mass: float | None = None

    @property
    def object_mass(self) -> float:
        """The object's mass (kg): `mass`, or the material's areal density times the outline's area."""
        return areal_density(self.material) * self.footprint.area if self.mass is None else float(self.mass)

    @classmethod
    def make(cls, material="paper", box_size=DEFAULT_BOX_SIZE, support=None, grid_n=6, cof_offset=(0.0, 0.0),
             shape: Polygon | None = None, mass: float | None = None):
        """Validate the inputs; `support=None` picks the material's own (feet for rubber, grid otherwise).
        `shape`: the outline (default the box of box_size's first two sides; box_size's height is used);
        `mass` (kg, default the material's areal density times the outline's area)."""
        mat = material if isinstance(material, Material) else get_material(material)
        support = mat.support if support is None else support
        if support not in SUPPORTS:
            raise PushlabError(f"unknown support {support!r}: allowed {', '.join(SUPPORTS)}")
        size = tuple(float(v) for v in box_size)
        if shape is not None and len(size) == 3:
            size = (shape.width, shape.length, size[2])
        if len(size) != 3 or not all(np.isfinite(size)) or min(size) <= 0.02 or max(size) > 0.5:
            raise PushlabError(f"box size must be three sides in (0.02, 0.5] m, got {size}")
        footprint = shape if shape is not None else Polygon.box(size[0], size[1])
        if int(grid_n) != grid_n or grid_n < 5 or grid_n > 20:
            raise PushlabError(f"grid_n must be an integer in [5, 20], got {grid_n}")
        off = tuple(float(v) for v in cof_offset)
        if len(off) != 2 or abs(off[0]) > size[0] / 4 or abs(off[1]) > size[1] / 4:
            raise PushlabError(f"cof_offset must be within a quarter of the box sides, got {cof_offset}")
        if mass is not None and not (np.isfinite(mass) and 0.0 < mass <= 20.0):
            raise PushlabError(f"object mass must be in (0, 20] kg, got {mass}")
        return cls(mat, size, support, int(grid_n), off, footprint, None if mass is None else float(mass))

    def support_points(self) -> np.ndarray:
        """Object-frame (x, y) of the support contact centres (m), shape (n, 2)."""
        w, l, _ = self.box_size
        shape = self.footprint
        if self.support == "feet":
            if shape.is_box:
                hx, hy = w / 2 - FOOT_RADIUS, l / 2 - FOOT_RADIUS
                return np.array([[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]])
            return _feet(shape)
        n = self.grid_n
        lo = shape.vertices.min(axis=0)
        xs = lo[0] + (np.arange(n) + 0.5) / n * w
        ys = lo[1] + (np.arange(n) + 0.5) / n * l
        gx, gy = np.meshgrid(xs, ys, indexing="ij")
        pts = np.stack([gx.ravel(), gy.ravel()], axis=1)
        return pts[shape.signed_distance(pts) < 0.0]

    def support_friction(self) -> np.ndarray:
        """Friction coefficient of each support contact, shape (n,): mean mu_s, centroid at the centre of
        friction (`centre_of_friction`)."""
        pts = self.support_points()
        rel = pts - pts.mean(axis=0)
        second = rel.T @ rel  # sum of r r^T about the support's mean (m^2)
        a = len(pts) * np.linalg.solve(second, self.centre_of_friction() - pts.mean(axis=0))
        weights = 1.0 + rel @ a
        if np.any(weights <= 0.05):
            raise PushlabError(f"cof_offset {self.cof_offset} needs a negative friction on some support")
        return self.material.mu_s * weights

    def centre_of_friction(self) -> np.ndarray:
        """The centre of friction (object frame, m): the outline's area centroid plus cof_offset."""
        return self.footprint.centroid + np.asarray(self.cof_offset, float)


def _feet(shape: Polygon) -> np.ndarray:
    """Feet of a non-box outline (object frame, m): its extreme points towards the four diagonals, each
    moved towards the centroid until the foot lies inside by its radius; duplicates dropped."""
    out: list[np.ndarray] = []
    c = shape.centroid
    for d in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
        p = shape.vertices[int(np.argmax(shape.vertices @ np.asarray(d, float)))]
        for t in np.linspace(0.0, 1.0, 101):
            q = p + t * (c - p)
            if shape.signed_distance(q) <= -FOOT_RADIUS:
                break
        if all(np.linalg.norm(q - o) > 2 * FOOT_RADIUS for o in out):
            out.append(q)
    return np.array(out)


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

    h = config.box_size[2]
    mat, shape, mass = config.material, config.footprint, config.object_mass
    box = world.add_body(name="box", pos=[0, 0, 0])
    # Planar joints (x, y, z slides and a yaw hinge), no tilt: with a free joint the box
    # rocks on its stiff support contacts while spinning and its weight gathers on a few
    # spheres, which is not the uniform pressure the support is meant to model. The z
    # slide keeps the weight on the contacts, so friction still follows the normal force.
    for axis, name in (((1, 0, 0), "box_x"), ((0, 1, 0), "box_y"), ((0, 0, 1), "box_z")):
        box.add_joint(name=name, type=mujoco.mjtJoint.mjJNT_SLIDE, axis=list(axis))
    box.add_joint(name="box_yaw", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, 0, 1])
    # Explicit inertia: the solid extruded outline of the object's mass (about its centroid; the product
    # of inertia is left out, as the object cannot tilt).
    ixx, iyy, _ = shape.second_moments / shape.area
    box.explicitinertial = True
    box.mass = mass
    box.ipos = [float(shape.centroid[0]), float(shape.centroid[1]), h / 2]
    box.inertia = [mass * (ixx + h * h / 12), mass * (iyy + h * h / 12), mass * (ixx + iyy)]
    if shape.is_box:
        w, l = config.box_size[:2]
        hulls = [box.add_geom(name="box_hull", type=mujoco.mjtGeom.mjGEOM_BOX, size=[w / 2, l / 2, h / 2],
                              pos=[0, 0, h / 2])]
    else:
        hulls = []
        for i, part in enumerate(shape.convex_parts()):
            prism = np.concatenate([np.column_stack([part, np.zeros(len(part))]),
                                    np.column_stack([part, np.full(len(part), h)])])
            spec.add_mesh(name=f"box_part{i}", uservert=prism.ravel().tolist())
            hulls.append(box.add_geom(name=f"box_hull{i}", type=mujoco.mjtGeom.mjGEOM_MESH, meshname=f"box_part{i}"))
    for hull in hulls:
        hull.rgba = [0.85, 0.75, 0.55, 1]
        hull.mass = 0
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


OBSTACLE_RGBA = (0.35, 0.45, 0.6, 1.0)
OBSTACLE_FRICTION = 0.3  # wood on wood, roughly: how an object slides along a wall it leans on


def add_obstacles(spec: mujoco.MjSpec, layout) -> list[str]:
    """Fixed geoms for a `pushlab.obstacles.Layout` on the table (before `compile_scene`); their names.

    They stand on the table (z from 0 to their height), in geom group 0 so the laser sees them, and with
    PUSH_BITS so the object and every pusher geom (tip, any Panda link) collide with them."""
    names = []
    for i, ob in enumerate(layout.obstacles):
        h = ob.height / 2
        if ob.kind == "box":
            geom = spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[ob.size[0] / 2, ob.size[1] / 2, h],
                                           quat=[np.cos(ob.angle / 2), 0, 0, np.sin(ob.angle / 2)])
        else:
            geom = spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[ob.size[0], h, 0])
        geom.name = f"obstacle{i}"
        geom.pos = [ob.centre[0], ob.centre[1], h]
        geom.rgba = list(OBSTACLE_RGBA)
        geom.contype, geom.conaffinity = PUSH_BITS, PUSH_BITS
        geom.friction = [OBSTACLE_FRICTION, 0.005, 0.0001]
        geom.condim = 3
        names.append(geom.name)
    return names

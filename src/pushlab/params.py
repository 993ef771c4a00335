"""The six uncertain physical parameters of thesis 3.2.3 and their priors (Table 4.2).

Reading of tau_ROTATING: Table 4.2 gives it in [0, 1] without a unit, while a
0.2 kg box has a maximum frictional torque of a few hundredths of N m. We read
it as a fraction of mu_s * m * g * R, R the largest distance (m) from the centre
of friction to the outline of the support: all support at the rim (four corner
feet) gives 1, uniform pressure on a 0.10 x 0.15 m box about 0.54. That is the
only reading under which both ends of the published range are physical, and
the MuJoCo world's measured spin torque checks it (tests/world).
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace

import numpy as np

from pushlab.errors import PushlabError
from pushlab.limits import MAX_SAMPLES, check_count, check_rng, real_array

GRAVITY = 9.81  # m/s^2

PARAM_NAMES = ("mu_s", "mu_p", "tau", "mass", "cof_x", "cof_y")

# (name, low, high, allowed) of the parameters with a physical range; tau is a fraction (module docstring).
_BOUNDS = (("mu_s", 0.0, np.inf, "a finite friction coefficient >= 0"),
           ("mu_p", 0.0, np.inf, "a finite friction coefficient >= 0"),
           ("tau", 0.0, 1.0, "a fraction in [0, 1]"),
           ("mass", 0.0, np.inf, "a finite mass > 0 kg"))


def _shown(value: np.ndarray, bad: np.ndarray):
    """A parameter's value for a message: the number, or the first offending entry of a batch."""
    if value.ndim == 0:
        return float(value)
    return f"{float(value.reshape(-1)[int(np.argmax(bad.reshape(-1)))])} (one of {value.size})"


def distinct_points(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The distinct rows (U, 2) of points (B, 2) and the index (B,) of each row among them.

    As complex numbers: a 1-D unique, several times faster than unique(axis=0), same groups. A batch
    that is one block repeated (a planning step: the parameter samples once per candidate) is found
    first, in O(B), so only the block is sorted."""
    points = np.asarray(points, float)
    n = len(points)
    period = n
    recur = np.flatnonzero(points[1:, 0] == points[0, 0])[:3] + 1 if n else []  # where the first x recurs
    for p in recur:
        if n % p == 0 and np.array_equal(points[p:], points[:-p]):
            period = int(p)
            break
    keys, inverse = np.unique(points[:period, 0] + 1j * points[:period, 1], return_inverse=True)
    return np.stack([keys.real, keys.imag], axis=1), np.tile(inverse.reshape(-1), n // max(period, 1))


@dataclass(frozen=True)
class PhysicalParams:
    """Physical parameters; each field a float or an array of shape (B,).

    mu_s: box-table friction coefficient (mu_SLIDING); mu_p: pusher-box friction
    coefficient (mu_SLIPPING); tau: maximum frictional torque as a fraction of
    mu_s m g R (see the module docstring); mass: kg; cof_x, cof_y: centre of
    friction in the object frame (m).
    """

    mu_s: float | np.ndarray
    mu_p: float | np.ndarray
    tau: float | np.ndarray
    mass: float | np.ndarray
    cof_x: float | np.ndarray
    cof_y: float | np.ndarray

    def __post_init__(self):
        for name, low, high, allowed in _BOUNDS:
            value = real_array(getattr(self, name), name)
            bad = ~np.isfinite(value) | (value < low) | (value > high) | ((value <= 0) if name == "mass" else False)
            if np.any(bad):
                raise PushlabError(f"{name} must be {allowed}, got {_shown(value, bad)}")
        for name in ("cof_x", "cof_y"):
            value = real_array(getattr(self, name), name)
            if not np.all(np.isfinite(value)):
                raise PushlabError(f"{name} must be a finite number of m, got {_shown(value, ~np.isfinite(value))}")

    def check_cof_inside(self, shape) -> None:
        """Refuse a centre of friction outside `shape`'s convex hull (a Polygon, object frame): the support is
        the object's bottom, so its centre of friction, a weighted mean of support points, lies within the
        hull of the outline (for a non-convex outline possibly in a concavity: a U's lies in its slot)."""
        cof = np.stack(np.broadcast_arrays(np.asarray(self.cof_x, float), np.asarray(self.cof_y, float)), axis=-1)
        # A planning batch repeats each sample for every candidate: check each distinct point once, against
        # the hull's edges (outside a convex polygon is outside the line of one of its edges).
        distinct = distinct_points(cof.reshape(-1, 2))[0]
        hull = shape.hull
        beyond = distinct @ hull.normals.T - np.sum(hull.normals * hull.edge_starts, axis=1)
        outside = np.max(beyond, axis=1, initial=-np.inf) > 0
        if np.any(outside):
            x, y = distinct[int(np.argmax(outside))]
            raise PushlabError(f"centre of friction cof_x={x:g}, cof_y={y:g} m lies outside the object "
                               f"{shape.name}: it must be inside the outline's convex hull (object frame)")

    def as_arrays(self, size: int) -> PhysicalParams:
        """The same parameters broadcast to arrays of shape (size,)."""
        return PhysicalParams(**{f.name: np.broadcast_to(np.asarray(getattr(self, f.name), float), (size,)).copy()
                                 for f in fields(self)})

    def take(self, index) -> PhysicalParams:
        return PhysicalParams(**{f.name: np.asarray(getattr(self, f.name))[index] for f in fields(self)})

    def __len__(self) -> int:
        return int(np.size(self.mu_s))

    def to_dict(self) -> dict:
        return {f.name: np.asarray(getattr(self, f.name)).tolist() for f in fields(self)}

    def with_values(self, **values) -> PhysicalParams:
        unknown = set(values) - set(PARAM_NAMES)
        if unknown:
            raise PushlabError(f"unknown parameter {sorted(unknown)[0]!r}: allowed {', '.join(PARAM_NAMES)}")
        return replace(self, **values)

    @staticmethod
    def tile(params: PhysicalParams, repeats: int) -> PhysicalParams:
        """Tile a batch of N parameter sets `repeats` times: shape (repeats * N,). The values were checked
        when `params` was made, so they are not checked again (a planning step tiles 100 samples 101 times)."""
        tiled = object.__new__(PhysicalParams)
        for f in fields(params):
            object.__setattr__(tiled, f.name, np.tile(np.atleast_1d(getattr(params, f.name)), repeats))
        return tiled


@dataclass(frozen=True)
class ParamPrior:
    """Independent priors on each parameter: uniform on [low, high] or a normal truncated to it.

    `kind` is "uniform" (Table 4.2) or "truncnorm" (mean at the centre of the bounds,
    standard deviation `spread` times the half-width).
    """

    low: PhysicalParams
    high: PhysicalParams
    kind: str = "uniform"
    spread: float = 0.5

    def __post_init__(self):
        if self.kind not in ("uniform", "truncnorm"):
            raise PushlabError(f"unknown prior kind {self.kind!r}: allowed uniform, truncnorm")
        for name in PARAM_NAMES:
            if getattr(self.low, name) > getattr(self.high, name):
                raise PushlabError(f"prior bounds of {name} are reversed")

    @classmethod
    def table_4_2(cls, box_width: float, kind: str = "uniform", centre=(0.0, 0.0)) -> ParamPrior:
        """Bounds of Table 4.2; centre of friction within +-REC_W/20 (m) of `centre` (object frame, m)."""
        c = box_width / 20.0
        cx, cy = (float(v) for v in centre)
        return cls(PhysicalParams(0.2, 0.4, 0.0, 0.1, cx - c, cy - c),
                   PhysicalParams(0.5, 0.8, 1.0, 0.5, cx + c, cy + c), kind)

    @classmethod
    def for_shape(cls, shape, kind: str = "uniform") -> ParamPrior:
        """Table 4.2 for any outline (a `pushlab.geometry.Polygon`): the centre of friction within +-W/20 (m)
        of its area centroid, W the outline's extent along the object's x (the box's REC_W)."""
        return cls.table_4_2(shape.width, kind, shape.centroid)

    def centred_on(self, values: dict[str, float]) -> ParamPrior:
        """The same prior with each named parameter's interval moved, width kept, to be centred on its
        value (for example an object's fitted parameters, `pushlab.models.fitted`); frictions and tau stay
        within their physical ranges (>= 0; tau <= 1), which may narrow an interval there."""
        low, high = {}, {}
        for name, value in values.items():
            half = 0.5 * (float(getattr(self.high, name)) - float(getattr(self.low, name)))
            lo, hi = float(value) - half, float(value) + half
            if name in ("mu_s", "mu_p", "tau", "mass"):
                lo = max(lo, 0.0 if name != "mass" else 1e-3)
            if name == "tau":
                hi = min(hi, 1.0)
            low[name], high[name] = lo, max(hi, lo)
        return replace(self, low=self.low.with_values(**low), high=self.high.with_values(**high))

    def mean(self) -> PhysicalParams:
        """The prior's mean (the thesis's "mean" method)."""
        return PhysicalParams(**{n: 0.5 * (getattr(self.low, n) + getattr(self.high, n)) for n in PARAM_NAMES})

    def sample(self, rng: np.random.Generator, n: int, fixed: tuple[str, ...] = ()) -> PhysicalParams:
        """Draw n parameter sets (arrays of shape (n,)), n in [1, MAX_SAMPLES]; names in `fixed` stay at the mean."""
        check_rng(rng)
        n = check_count(n, "the number of parameter samples n", 1, MAX_SAMPLES)
        out = {}
        for name in PARAM_NAMES:
            lo, hi = float(getattr(self.low, name)), float(getattr(self.high, name))
            if name in fixed or hi == lo:
                out[name] = np.full(n, float(getattr(self.mean(), name)))
            elif self.kind == "uniform":
                out[name] = rng.uniform(lo, hi, n)
            else:
                from scipy.stats import truncnorm  # scipy.stats takes a second to import: only when used

                centre, sd = 0.5 * (lo + hi), self.spread * 0.5 * (hi - lo)
                out[name] = truncnorm.rvs((lo - centre) / sd, (hi - centre) / sd, loc=centre, scale=sd,
                                          size=n, random_state=rng)
        return PhysicalParams(**out)


def parse_params(text: str, prior: ParamPrior) -> PhysicalParams:
    """`mean`, or `mu_s=..,mu_p=..,tau=..,mass=..,cof_x=..,cof_y=..` (any subset; the rest at the mean)."""
    base = prior.mean()
    if text.strip() == "mean":
        return base
    values = {}
    for item in text.split(","):
        name, sep, value = item.partition("=")
        name = name.strip()
        if not sep:
            raise PushlabError(f"malformed parameter {item!r}: expected name=value or 'mean'")
        if name not in PARAM_NAMES:
            raise PushlabError(f"unknown parameter {name!r}: allowed {', '.join(PARAM_NAMES)}")
        if name in values:
            raise PushlabError(f"parameter {name} given twice in {text!r}: give each at most once")
        try:
            values[name] = float(value)
        except ValueError:
            raise PushlabError(f"malformed number {value!r} for {name}") from None
    return base.with_values(**values)

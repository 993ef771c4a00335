"""Box-bottom materials of thesis 4.3.1: masses of Table 4.1 and friction on a wooden table.

Friction coefficients (kinetic, box bottom on dry wood). Sources: the Engineering
ToolBox table "Friction and Friction Coefficients for various Materials"
(engineeringtoolbox.com/friction-coefficients-d_778.html: wood on clean dry wood
0.25-0.5; hard plastic on dry wood ~0.4 static, lower kinetic; rubber on dry wood
0.7-0.95 static for solid rubber) and the classic Marks' Standard Handbook for
Mechanical Engineers table of sliding friction. Each value is taken inside the
published range for the pair and then kept inside Table 4.2's prior for mu_s,
[0.2, 0.5], so the planner's prior covers the truth:

- acrylic (hard, smooth plastic on wood): 0.25, the most slippery (thesis 4.3.1);
- paper (a paper sheet is wood fibre, so wood on wood, low end): 0.32;
- cotton (fabric on wood): 0.40;
- rubber (rubber felt feet at the corners, thesis 4.3.1; felt on wood is lower
  than solid rubber): 0.48, the stickiest.

The pusher-box friction mu_p (gripper on the box side, a cardboard box) is 0.5 for
every material, inside Table 4.2's [0.4, 0.8].
"""

from __future__ import annotations

from dataclasses import dataclass

from pushlab.errors import PushlabError


@dataclass(frozen=True)
class Material:
    """A box bottom: name, box mass (kg, Table 4.1), mu_s on wood, mu_p pusher-box, default support."""

    name: str
    mass: float
    mu_s: float
    mu_p: float
    support: str  # "grid" (flat bottom, uniform pressure) or "feet" (four corner feet)


MATERIALS: dict[str, Material] = {
    "paper": Material("paper", 0.220, 0.32, 0.5, "grid"),
    "acrylic": Material("acrylic", 0.350, 0.25, 0.5, "grid"),
    "cotton": Material("cotton", 0.190, 0.40, 0.5, "grid"),
    "rubber": Material("rubber", 0.195, 0.48, 0.5, "feet"),
}


MATERIAL_KEYS = ("name", "mass", "mu_s", "mu_p", "support")


def read_material(path) -> Material:
    """A material from a JSON file (`pushlab calibrate` writes one): an object with MATERIAL_KEYS (mass kg,
    mu_s, mu_p friction coefficients, support grid|feet); other keys (the calibration's record) are ignored.
    A missing file or a bad value raises PushlabError naming it."""
    import json
    from pathlib import Path

    try:
        raw = json.loads(Path(path).read_text())
    except (OSError, ValueError) as exc:
        raise PushlabError(f"cannot read the material file {path}: {exc}") from None
    if not isinstance(raw, dict) or any(k not in raw for k in MATERIAL_KEYS):
        raise PushlabError(f"material file {path} must be a JSON object with {', '.join(MATERIAL_KEYS)}")
    try:
        mass, mu_s, mu_p = (float(raw[k]) for k in ("mass", "mu_s", "mu_p"))
    except (TypeError, ValueError):
        raise PushlabError(f"material file {path}: mass, mu_s and mu_p must be numbers") from None
    if not (0.0 < mass <= 20.0 and 0.0 < mu_s <= 2.0 and 0.0 <= mu_p <= 2.0):
        raise PushlabError(f"material file {path}: need mass in (0, 20] kg, mu_s in (0, 2], mu_p in [0, 2], got "
                           f"{mass}, {mu_s}, {mu_p}")
    if raw["support"] not in ("grid", "feet"):
        raise PushlabError(f"material file {path}: support must be grid or feet, got {raw['support']!r}")
    return Material(str(raw["name"]), mass, mu_s, mu_p, raw["support"])


def get_material(name: str) -> Material:
    """The material called `name`, or read from `name` when it ends in .json (`read_material`); an unknown
    name raises PushlabError listing the known ones."""
    if isinstance(name, str) and name.endswith(".json"):
        return read_material(name)
    try:
        return MATERIALS[name]
    except (KeyError, TypeError):
        raise PushlabError(f"unknown material {name!r}: known materials are {', '.join(MATERIALS)} "
                           "or a .json material file") from None

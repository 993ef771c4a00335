"""The MIT push evaluation files (`eval/SURFACE_SHAPE_LSTYPE_vSPEED.mat`) and their pairing.

The quadratic and poly4 files of one surface, shape and speed hold the same pushes
(each with its own baseline prediction): `load_eval_dir` pairs them into one
`PushGroup` so every push counts once.
"""

from __future__ import annotations

import re
import zlib
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import scipy.io

from pushlab.errors import PushlabError, corrupt_file, missing_file

WHAT = ("MIT push eval .mat (MATLAB v5) with record_all structs "
        "(init_pose_gt, final_pose_gt, final_pose_sim, init_tip_pt, final_tip_pt), mu, shape_id, vel")
_NAME = re.compile(r"^(?P<surface>[^_]+)_(?P<shape>[^_]+)_(?P<ls>quadratic|poly4)_v(?P<vel>\d+)$")
LS_TYPES = ("quadratic", "poly4")


@dataclass(frozen=True)
class EvalFile:
    """One eval file. Poses (N, 3) world [x m, y m, theta rad]; tips (N, 2) world m.

    final_pose_sim is the file's own baseline simulator prediction; mu its pusher friction.
    """

    path: Path
    surface: str
    shape: str
    ls_type: str
    vel: int
    mu: float
    init_pose: np.ndarray
    final_pose: np.ndarray
    final_pose_sim: np.ndarray
    init_tip: np.ndarray
    final_tip: np.ndarray

    def __len__(self) -> int:
        return len(self.init_pose)


def _field(records, name: str, width: int) -> np.ndarray:
    arr = np.array([np.asarray(getattr(r, name), dtype=float).reshape(-1) for r in records])
    if arr.ndim != 2 or arr.shape[1] != width or not np.all(np.isfinite(arr)):
        raise ValueError(f"record_all.{name} must hold {width} finite numbers per push")
    return arr


def read_eval(path) -> EvalFile:
    """Read one eval .mat file; PushlabError naming the file on a missing or corrupt one."""
    path = Path(path)
    if not path.is_file():
        raise missing_file(path, WHAT)
    try:
        mat = scipy.io.loadmat(str(path), squeeze_me=True, struct_as_record=False)
        records = np.atleast_1d(mat["record_all"])
        if len(records) == 0:
            raise ValueError("record_all is empty")
        fields = {
            "init_pose": _field(records, "init_pose_gt", 3),
            "final_pose": _field(records, "final_pose_gt", 3),
            "final_pose_sim": _field(records, "final_pose_sim", 3),
            "init_tip": _field(records, "init_tip_pt", 2),
            "final_tip": _field(records, "final_tip_pt", 2),
        }
        mu = float(mat["mu"])
        shape, surface = str(mat["shape_id"]), str(mat["surface_type"])
        vel, ls_type = int(round(float(mat["vel"]))), str(mat["ls_type"])
    except (OSError, ValueError, KeyError, TypeError, AttributeError, IndexError, NotImplementedError,
            zlib.error, scipy.io.matlab.MatReadError) as exc:
        raise corrupt_file(path, WHAT, f"{type(exc).__name__}: {exc}") from None
    if ls_type not in LS_TYPES:
        raise corrupt_file(path, WHAT, f"ls_type {ls_type!r} is not one of {', '.join(LS_TYPES)}")
    return EvalFile(path, surface, shape, ls_type, vel, mu, **fields)


@dataclass(frozen=True)
class PushGroup:
    """The pushes of one (surface, shape, speed), counted once, with each file's baseline.

    baselines: {"quadratic": (N, 3), "poly4": (N, 3)} predicted final poses (those present).
    """

    surface: str
    shape: str
    vel: int
    mu: float
    init_pose: np.ndarray
    final_pose: np.ndarray
    init_tip: np.ndarray
    final_tip: np.ndarray
    baselines: dict

    def __len__(self) -> int:
        return len(self.init_pose)


def _key(f: EvalFile) -> np.ndarray:
    return np.concatenate([f.init_pose, f.final_pose, f.init_tip, f.final_tip], axis=1)


def _pair(files: list[EvalFile]) -> PushGroup:
    first = files[0]
    baselines = {first.ls_type: first.final_pose_sim}
    for other in files[1:]:
        if len(other) != len(first):
            raise PushlabError(f"{other.path} has {len(other)} pushes but {first.path} has {len(first)}: "
                               "the quadratic and poly4 files of one shape and speed must hold the same pushes")
        a, b = _key(first), _key(other)
        if np.allclose(a, b, atol=1e-9):
            order = np.arange(len(b))
        else:  # same pushes in another order: match each push by its measured data
            order = np.lexsort(b.T[::-1])[np.argsort(np.lexsort(a.T[::-1]))]
            if not np.allclose(a, b[order], atol=1e-9):
                raise PushlabError(f"{other.path} and {first.path} do not hold the same pushes")
        baselines[other.ls_type] = other.final_pose_sim[order]
    return PushGroup(first.surface, first.shape, first.vel, first.mu, first.init_pose, first.final_pose,
                     first.init_tip, first.final_tip, baselines)


def load_eval_dir(directory) -> list[PushGroup]:
    """Every eval file in `directory` (`DIR/eval` when given the dataset root), paired by
    (surface, shape, speed), sorted by surface, shape, speed."""
    directory = Path(directory)
    if (directory / "eval").is_dir():
        directory = directory / "eval"
    if not directory.is_dir():
        raise PushlabError(f"{directory}: no such directory (expected the MIT push data folder with eval/*.mat)")
    paths = sorted(p for p in directory.glob("*.mat") if _NAME.match(p.stem))
    if not paths:
        raise PushlabError(f"{directory}: no eval files named SURFACE_SHAPE_LSTYPE_vSPEED.mat")
    groups: dict[tuple, list[EvalFile]] = {}
    for p in paths:
        f = read_eval(p)
        groups.setdefault((f.surface, f.shape, f.vel), []).append(f)
    return [_pair(sorted(files, key=lambda f: LS_TYPES.index(f.ls_type))) for _, files in sorted(groups.items())]

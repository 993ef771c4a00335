"""One raw trial of the MIT push dataset (`trials/*.json`): full time series."""

from __future__ import annotations

import json
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pushlab.errors import corrupt_file, missing_file

WHAT = "MIT push trial JSON with tip_pose, object_pose, ft_wrench rows [t, a, b, c]"
_NAME = re.compile(r"surface=(?P<surface>[^_]+)_shape=(?P<shape>[^_]+)_a=(?P<a>[-0-9.]+)_v=(?P<v>[-0-9.]+)"
                   r"_i=(?P<i>[-0-9.]+)_s=(?P<s>[-0-9.]+)_t=(?P<t>[-0-9.]+)")


@dataclass(frozen=True)
class Trial:
    """tip_pose, object_pose: (T, 4) rows [unix time s, x m, y m, theta rad] (world);
    ft_wrench: (T, 4) rows [t s, fx N, fy N, torque N m]; info: fields parsed from the
    file name (surface, shape, a acceleration, v speed mm/s, i contact position, s side,
    t angle rad), empty when the name does not follow the dataset's pattern."""

    tip_pose: np.ndarray
    object_pose: np.ndarray
    ft_wrench: np.ndarray
    info: dict


def read_trial(path) -> Trial:
    path = Path(path)
    if not path.is_file():
        raise missing_file(path, WHAT)
    try:
        doc = json.loads(path.read_text())
        arrays = {}
        for key in ("tip_pose", "object_pose", "ft_wrench"):
            arr = np.asarray(doc[key], dtype=float)
            if arr.ndim != 2 or arr.shape[1] != 4 or len(arr) == 0:
                raise ValueError(f"{key} must be a non-empty list of 4-number rows, got shape {arr.shape}")
            arrays[key] = arr
    except (OSError, UnicodeDecodeError, json.JSONDecodeError, KeyError, TypeError, ValueError) as exc:
        raise corrupt_file(path, WHAT, str(exc)) from None
    match = _NAME.search(path.stem)
    info: dict = {}
    if match:
        info = {k: (v if k in ("surface", "shape") else float(v)) for k, v in match.groupdict().items()}
    return Trial(info=info, **arrays)

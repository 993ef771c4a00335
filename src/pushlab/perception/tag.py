"""The fiducial tag on the object's top face and its detector: an AprilTag of the 36h11 family, drawn and found
by OpenCV's ArUco module (`cv2.aruco`, DICT_APRILTAG_36h11, sub-pixel corner refinement).

`tag_texture(pixels)` is the square image the world pastes on the top face (the tag with a white margin of
`MARGIN` of the side on each sides); `tag_side(shape)` the side (m) of that square, the largest axis-aligned
square about the outline's area centroid that fits inside it with `INSET` to spare; the tag's black square is
`1 - 2 MARGIN` of that side. `detect(gray)` gives the tag's four corners in pixels (top-left, top-right,
bottom-right, bottom-left of the tag as drawn; with the tag pasted unrotated the first edge runs along the
object's +x).
"""

from __future__ import annotations

import cv2
import numpy as np

from pushlab.geometry import Polygon

TAG_ID = 0
MARGIN = 0.1  # of the pasted square's side, white on each side of the tag
INSET = 0.005  # m kept between the pasted square and the outline
MAX_SIDE = 0.08  # m
_DICTIONARY = cv2.aruco.getPredefinedDictionary(cv2.aruco.DICT_APRILTAG_36h11)


def tag_texture(pixels: int = 256) -> np.ndarray:
    """The pasted square (pixels, pixels, 3) uint8: the tag, white margins."""
    inner = int(round(pixels * (1 - 2 * MARGIN)))
    tag = cv2.aruco.generateImageMarker(_DICTIONARY, TAG_ID, inner, borderBits=1)
    pad = (pixels - inner) // 2
    tag = np.pad(tag, ((pad, pixels - inner - pad), (pad, pixels - inner - pad)), constant_values=255)
    return np.repeat(tag[:, :, None], 3, axis=2)


def tag_side(shape: Polygon) -> float:
    """The pasted square's side (m) for `shape`: the largest centred on the area centroid that fits (module
    docstring), at most MAX_SIDE."""
    region = shape.shapely.buffer(-INSET)
    lo, hi = 0.0, MAX_SIDE / 2
    cx, cy = shape.centroid
    import shapely

    for _ in range(30):
        mid = 0.5 * (lo + hi)
        if region.contains(shapely.box(cx - mid, cy - mid, cx + mid, cy + mid)):
            lo = mid
        else:
            hi = mid
    return 2 * lo


def detect(gray: np.ndarray) -> np.ndarray | None:
    """The tag's corners (4, 2) in pixels (x right, y down) in a grey image (H, W) uint8, or None if not found."""
    params = cv2.aruco.DetectorParameters()
    params.cornerRefinementMethod = cv2.aruco.CORNER_REFINE_SUBPIX
    corners, ids, _ = cv2.aruco.ArucoDetector(_DICTIONARY, params).detectMarkers(gray)
    if ids is None:
        return None
    for c, i in zip(corners, ids.ravel(), strict=True):
        if int(i) == TAG_ID:
            return np.asarray(c, float).reshape(4, 2)
    return None

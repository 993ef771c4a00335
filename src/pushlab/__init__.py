"""pushlab: planar pushing with a physics-based model (Liu, MIT 2011, and beyond)."""

from pushlab.errors import PushlabError
from pushlab.geometry import Polygon, Pose, pose_distance
from pushlab.push import Push

__all__ = ["Polygon", "Pose", "Push", "PushlabError", "pose_distance"]
__version__ = "0.1.0"

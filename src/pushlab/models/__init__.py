"""Push models: the thesis's (Chapter 2) and the ellipsoidal limit surface."""

from __future__ import annotations

from pushlab.errors import PushlabError
from pushlab.models.base import PushModel, Rollout, predict

MODEL_NAMES = ("thesis", "limit-surface")


def get_model(name: str) -> PushModel:
    """The batched model called `name` ("thesis" or "limit-surface")."""
    if name == "thesis":
        from pushlab.models.thesis import ThesisModel

        return ThesisModel()
    if name == "limit-surface":
        from pushlab.models.limit_surface import LimitSurfaceModel

        return LimitSurfaceModel()
    raise PushlabError(f"unknown model {name!r}: allowed {', '.join(MODEL_NAMES)}")


__all__ = ["MODEL_NAMES", "PushModel", "Rollout", "get_model", "predict"]

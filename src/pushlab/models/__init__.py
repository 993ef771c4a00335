"""Push models: the thesis's (Chapter 2, two readings of its TRANSLATION_ONLY) and the ellipsoidal
limit surface."""

from __future__ import annotations

from pushlab.errors import PushlabError
from pushlab.models.base import PushModel, Rollout, predict

MODEL_NAMES = ("thesis", "thesis-literal", "limit-surface")


def get_model(name: str) -> PushModel:
    """The batched model called `name`, one of MODEL_NAMES: "thesis" (the contact slips in
    TRANSLATION_ONLY), "thesis-literal" (it sticks) or "limit-surface"."""
    if name in ("thesis", "thesis-literal"):
        from pushlab.models.thesis import ThesisModel

        return ThesisModel(slip=name == "thesis")
    if name == "limit-surface":
        from pushlab.models.limit_surface import LimitSurfaceModel

        return LimitSurfaceModel()
    raise PushlabError(f"unknown model {name!r}: allowed {', '.join(MODEL_NAMES)}")


__all__ = ["MODEL_NAMES", "PushModel", "Rollout", "get_model", "predict"]

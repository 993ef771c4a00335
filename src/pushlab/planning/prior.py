"""The planner's (and the filter's) prior and batched model, from the task's prior and, when given, an
object's fitted parameters (`pushlab.models.fitted`)."""

from __future__ import annotations

from pushlab.models import get_model
from pushlab.models.fitted import model_reading_tau
from pushlab.params import ParamPrior


def planning_prior_and_model(prior: ParamPrior, model_name: str, fitted: dict[str, float] | None = None,
                             learning: bool = False):
    """The planner's (and the filter's) prior and batched model. With `fitted` (the "params" of a
    fitted-object file, `read_fitted`), the prior's intervals are centred on the fitted values (the
    planner's belief about the object, not the world's truth) and the model reads tau as the fit did.

    With `learning` (a belief filter learns the parameters from the pushes) the model reads tau too: the
    filter's particles carry tau, and a limit surface whose torque ratio came from uniform pressure would
    ignore it, so the belief could never learn how hard the object is to turn. The rubber box stands on its
    corners (its torque ratio about 0.075 m where uniform pressure gives 0.048 m); with c from pressure the
    filter predicted its turns 30-60 % too large, trusted that over the tracker, and in the `gap` preset
    believed it turned 10-20 deg further than it had, so it met the jambs (docs/obstacles.md)."""
    if fitted:
        return prior.centred_on(fitted), model_reading_tau(model_name)
    return prior, model_reading_tau(model_name) if learning else get_model(model_name)

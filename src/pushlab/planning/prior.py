"""The planner's (and the filter's) prior and batched model, from the task's prior and, when given, an
object's fitted parameters (`pushlab.models.fitted`)."""

from __future__ import annotations

from pushlab.models import get_model
from pushlab.models.fitted import model_reading_tau
from pushlab.params import ParamPrior


def planning_prior_and_model(prior: ParamPrior, model_name: str, fitted: dict[str, float] | None = None):
    """The planner's (and the filter's) prior and batched model. With `fitted` (the "params" of a
    fitted-object file, `read_fitted`), the prior's intervals are centred on the fitted values (the
    planner's belief about the object, not the world's truth) and the model reads tau as the fit did."""
    if not fitted:
        return prior, get_model(model_name)
    return prior.centred_on(fitted), model_reading_tau(model_name)

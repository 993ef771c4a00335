"""Which push next: the sampling planner of Alg 3.2-3.4 with its look-ahead (`planner`), the cost
functions of 4.3 (`costs`), and the planner's prior and model from an object's fit (`prior`)."""

from pushlab.planning.planner import BaselinePlanner, EdgePush, Plan, Planner, PlannerConfig

__all__ = ["BaselinePlanner", "EdgePush", "Plan", "Planner", "PlannerConfig"]

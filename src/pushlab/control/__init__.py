"""The loops that act: the thesis's stop-and-look loop (Alg 3.1: perceive, plan one push, execute,
look again; `stop_and_look`)."""

from pushlab.control.stop_and_look import GOAL, GOAL_TOLERANCE, MAX_PUSHES, ExperimentRecord, PushRecord, run_experiment

__all__ = ["GOAL", "GOAL_TOLERANCE", "MAX_PUSHES", "ExperimentRecord", "PushRecord", "run_experiment"]

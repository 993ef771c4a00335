"""Readers for real push data: the MIT MCube planar pushing dataset (Yu et al. 2016)."""

from pushlab.realdata.eval_files import EvalFile, PushGroup, load_eval_dir, read_eval
from pushlab.realdata.trials import Trial, read_trial
from pushlab.shapes import read_shapes, shape_polygon

__all__ = ["EvalFile", "PushGroup", "Trial", "load_eval_dir", "read_eval", "read_shapes", "read_trial",
           "shape_polygon"]

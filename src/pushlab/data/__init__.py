"""Readers for real push data: the MIT MCube planar pushing dataset (Yu et al. 2016)."""

from pushlab.data.eval_files import EvalFile, PushGroup, load_eval_dir, read_eval
from pushlab.data.shapes import read_shapes, shape_polygon
from pushlab.data.trials import Trial, read_trial

__all__ = ["EvalFile", "PushGroup", "Trial", "load_eval_dir", "read_eval", "read_shapes", "read_trial",
           "shape_polygon"]

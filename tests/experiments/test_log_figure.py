"""The demo figure draws any number of pushes, with or without rendered views."""

import json

import matplotlib.image as mpimg
import numpy as np
import pytest

from pushlab.experiments.log_figure import plot_demo
from pushlab.geometry import Polygon

BOX = Polygon.box(0.10, 0.15)


def _record(n: int) -> dict:
    pushes = []
    for i in range(n):
        before, after = [0.02 * i, 0.0, 0.0], [0.02 * (i + 1), 0.0, 0.01]
        pushes.append({"before": before, "true_before": before, "predicted": after, "perceived": after,
                       "true": after, "states": ["NO_CONTACT", "TRANSLATION_ONLY"], "expected_cost": 0.1,
                       "fault": "object lost" if i == n - 1 else None,
                       "push": {"start": [0.02 * i - 0.065, 0.0], "direction": 0.0, "distance": 0.05}})
    return {"reached": False, "fault": None, "final_true_distance": 0.1, "final_perceived_distance": 0.1,
            "start_true": [0.0, 0.0, 0.0], "goal": [0.2, 0.0, 0.0], "pushes": pushes}


@pytest.mark.parametrize("views", [None, "images"])
def test_demo_figure_grows_a_row_of_panels_per_five_pushes(tmp_path, views):
    image = np.full((60, 80, 3), 0.5)
    heights = []
    for n in (0, 3, 11):
        path = tmp_path / f"demo{n}.png"
        plot_demo(json.loads(json.dumps(_record(n))), BOX, path, title=f"{n} pushes",
                  views=(image, image) if views else None, note="No rendered view: no GL backend.")
        heights.append(mpimg.imread(path).shape[0])
    assert heights[0] < heights[1] < heights[2]  # 0, 1 and 3 rows of push panels

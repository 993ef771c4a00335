"""The pressure-grid fit: a sequential cone programme that recovers a pressure from the pushes it made."""

from __future__ import annotations

import numpy as np
import pytest

from pushlab.errors import PushlabError
from pushlab.geometry import Polygon
from pushlab.models.exact_limit_surface import ExactLimitSurfaceModel, pressure_cells
from pushlab.params import PhysicalParams
from pushlab.realdata.pressure_fit import fit_pressure, objective, residuals

BOX = Polygon.box(0.09, 0.12)


def _pushes(n, seed):
    rng = np.random.default_rng(seed)
    starts = np.stack([np.full(n, -0.055), rng.uniform(-0.05, 0.05, n)], 1)
    return starts, rng.uniform(-0.4, 0.4, n)


def test_the_fit_recovers_the_side_that_carries_the_pressure():
    pts, basis = pressure_cells(BOX.vertices, 2, 40)
    starts, dirs = _pushes(12, 0)

    def simulate(weights, mu):
        params = PhysicalParams(0.3, 0.3, mu, 0.2, 0.0, 0.0).as_arrays(len(starts))
        return ExactLimitSurfaceModel(pressure=(pts, weights), step=0.004).rollout(
            BOX, np.zeros((len(starts), 3)), starts, dirs, np.full(len(starts), 0.05), params, 0.005).poses

    q_true = np.array([0.55, 0.05, 0.35, 0.05])  # cells (x-, y-), (x-, y+), (x+, y-), (x+, y+): most on y < 0
    truth = simulate(basis @ q_true, 0.3)
    fitted = fit_pressure(simulate, truth, basis, iterations=4)
    start, end = fitted.objective[0], fitted.objective[-1]
    assert end < 0.5 * start and list(fitted.objective) == sorted(fitted.objective, reverse=True)
    assert np.all(fitted.q >= 0) and fitted.q.sum() == pytest.approx(1.0)
    uniform = np.count_nonzero(basis, axis=0) / len(basis)
    assert np.abs(fitted.q - q_true).sum() < np.abs(uniform - q_true).sum()
    assert objective(residuals(truth, truth)) == 0.0
    with pytest.raises(PushlabError, match="at least one"):
        fit_pressure(simulate, truth[:0], basis)

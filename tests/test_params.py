import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pushlab.errors import PushlabError
from pushlab.params import PARAM_NAMES, ParamPrior, PhysicalParams, parse_params

PRIOR = ParamPrior.table_4_2(0.10)


@pytest.mark.parametrize("kind", ["uniform", "truncnorm"])
def test_samples_stay_within_table_4_2(kind):
    prior = ParamPrior.table_4_2(0.10, kind)
    s = prior.sample(np.random.default_rng(0), 5000)
    for name in PARAM_NAMES:
        values = getattr(s, name)
        assert values.min() >= getattr(prior.low, name) and values.max() <= getattr(prior.high, name)
        # Both priors are symmetric about the centre of the bounds.
        assert values.mean() == pytest.approx(getattr(prior.mean(), name), abs=0.02 * (getattr(prior.high, name)
                                                                                      - getattr(prior.low, name)))
    assert s.cof_x.max() <= 0.005 and s.cof_x.min() >= -0.005


def test_truncnorm_is_narrower_than_uniform():
    rng = np.random.default_rng(1)
    u = ParamPrior.table_4_2(0.10, "uniform").sample(rng, 5000).mu_s.std()
    t = ParamPrior.table_4_2(0.10, "truncnorm").sample(rng, 5000).mu_s.std()
    assert t < 0.8 * u


def test_mean_and_same_seed():
    m = PRIOR.mean()
    assert (m.mu_s, m.mu_p, m.tau, m.mass, m.cof_x, m.cof_y) == pytest.approx((0.35, 0.6, 0.5, 0.3, 0.0, 0.0))
    a, b = (PRIOR.sample(np.random.default_rng(3), 10) for _ in range(2))
    assert a.to_dict() == b.to_dict()


def test_parse_params_and_refusals():
    p = parse_params("mu_s=0.3,cof_x=0.001", PRIOR)
    assert p.mu_s == 0.3 and p.cof_x == 0.001 and p.tau == 0.5
    for bad in ("mu_s", "mu_s=abc", "speed=1"):
        with pytest.raises(PushlabError):
            parse_params(bad, PRIOR)
    with pytest.raises(PushlabError, match="mass"):
        PhysicalParams(0.3, 0.5, 0.5, -0.2, 0.0, 0.0)
    with pytest.raises(PushlabError, match="kind"):
        ParamPrior.table_4_2(0.1, "cauchy")


@given(st.floats(0.0, 1.5), st.floats(0.0, 1.0), st.floats(-0.004, 0.004))
@settings(max_examples=60, deadline=None)
def test_a_prior_centred_on_fitted_values_keeps_its_widths_and_physical_ranges(mu_p, tau, cof_x):
    prior = ParamPrior.table_4_2(0.10)
    moved = prior.centred_on({"mu_p": mu_p, "tau": tau, "cof_x": cof_x})
    assert float(moved.mean().cof_x) == pytest.approx(cof_x)
    assert float(moved.high.cof_x - moved.low.cof_x) == pytest.approx(float(prior.high.cof_x - prior.low.cof_x))
    assert moved.low.mu_p >= 0.0 and moved.low.tau >= 0.0 and moved.high.tau <= 1.0
    if mu_p >= 0.2:  # the interval fits above 0: centred exactly
        assert float(moved.mean().mu_p) == pytest.approx(mu_p)
    assert moved.low.mu_s == prior.low.mu_s and moved.high.mass == prior.high.mass  # others untouched

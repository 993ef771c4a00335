import argparse
import json
import math

import numpy as np
import pytest

from pushlab.errors import PushlabError
from pushlab.experiments.config import CampaignConfig, Cell, parse_cof_offset, parse_push_distances


def test_default_grid_is_the_thesis_grid():
    cfg = CampaignConfig()
    cells = cfg.cells()
    physics = [c for c in cells if c.method != "baseline"]
    assert len(physics) == 2 * 2 * 4 and len(cells) - len(physics) == 4
    assert len(cfg.trials_list()) == 200  # 160 physics-based and 40 baseline trials
    assert all(c.push_distances == () and c.cost is None for c in cells if c.method == "baseline")


def test_seeds_do_not_depend_on_filters_or_workers():
    full = {c.grid_values().__repr__(): c for c in CampaignConfig().cells()}
    few = CampaignConfig(materials=("rubber",), methods=("mean",), costs=("safety",)).cells()
    assert len(few) == 1
    same = full[few[0].grid_values().__repr__()]
    assert same.hash == few[0].hash
    a, b = few[0].trial_seed(3), same.trial_seed(3)
    assert np.array_equal(a.generate_state(4), b.generate_state(4))
    assert not np.array_equal(a.generate_state(4), few[0].trial_seed(4).generate_state(4))


def test_seed_changes_the_hash_and_the_numbers():
    a = CampaignConfig(seed=1).cells()[0]
    b = CampaignConfig(seed=2).cells()[0]
    assert a.hash != b.hash
    assert not np.array_equal(a.trial_seed(0).generate_state(2), b.trial_seed(0).generate_state(2))


@pytest.mark.parametrize("kwargs, word", [({"materials": ("wood",)}, "wood"), ({"methods": ("greedy",)}, "greedy"),
                                          ({"costs": ("time",)}, "time"), ({"pusher": "hand"}, "hand"),
                                          ({"trials": 0}, "trials"), ({"cof_offsets": ((0.2, 0.0),)}, "cof")])
def test_bad_configuration_names_the_value(kwargs, word):
    with pytest.raises(PushlabError, match=word):
        CampaignConfig(**kwargs)


def test_parsers():
    assert parse_cof_offset("0.005,-0.01") == (0.005, -0.01)
    assert parse_push_distances("0.02,0.04,0.02+0.08") == ((0.02,), (0.04,), (0.02, 0.08))
    for bad in ("0.01", "a,b"):
        with pytest.raises(PushlabError, match="cof-offset"):
            parse_cof_offset(bad)
    with pytest.raises(PushlabError, match="0.0x"):
        parse_push_distances("0.02,0.0x")
    with pytest.raises(PushlabError, match="push distances"):
        CampaignConfig(push_distance_sets=((-0.02,),))


def test_common_random_numbers_across_methods_models_and_estimators():
    plain = CampaignConfig(methods=("sampling", "mean", "baseline")).cells()
    belief = CampaignConfig(methods=("belief",), estimator="filter", model="limit-surface").cells()
    paper = [c for c in plain + belief if c.material == "paper"]
    seeds = {tuple(c.trial_seed(2).generate_state(4)) for c in paper}
    assert len(seeds) == 1  # every row of a comparison sees the same starts and noise
    assert len({c.hash for c in paper}) == len(paper)  # while the cells stay distinct
    moved = CampaignConfig(calibration_offsets=((0.01, 0.0),)).cells()[0]
    assert tuple(moved.trial_seed(2).generate_state(4)) not in seeds


def test_belief_method_needs_the_filter_and_offsets_are_bounded():
    with pytest.raises(PushlabError, match="estimator filter"):
        CampaignConfig(methods=("belief",))
    with pytest.raises(PushlabError, match="calibration offset"):
        CampaignConfig(calibration_offsets=((0.2, 0.0),))
    with pytest.raises(PushlabError, match="estimator"):
        CampaignConfig(estimator="kalman")


def test_shapes_are_a_grid_dimension_and_the_default_box_keeps_its_hashes():
    from pushlab.experiments.config import DEFAULT_SHAPE, TASKS, Cell, resolve_shape

    tri = resolve_shape("polygon:0,0,0.12,0,0,0.12")
    cfg = CampaignConfig(materials=("paper",), methods=("sampling",), costs=("distance",),
                         shapes=(resolve_shape(DEFAULT_SHAPE), tri), goal=TASKS["turn"])
    box_cell, tri_cell = cfg.cells()
    assert tri_cell.polygon().area == pytest.approx(0.0072) and "polygon" in tri_cell.label()
    assert box_cell.world_code != tri_cell.world_code
    # The default shape and goal leave a cell's dict (hash) and seed as they were.
    plain = Cell("paper", "sampling", "distance")
    assert "shape" not in plain.to_dict() and "goal" not in plain.to_dict()
    assert Cell.from_dict(tri_cell.to_dict()) == tri_cell
    assert box_cell.world_code == plain.world_code


def test_goals_are_checked_against_the_workspace():
    from pushlab.experiments.config import parse_goal

    assert parse_goal("0.10,0.10,90").theta == pytest.approx(math.pi / 2)
    with pytest.raises(PushlabError, match="outside the workspace"):
        parse_goal("0.5,0,0")
    with pytest.raises(PushlabError, match="X,Y,THETA_DEG"):
        parse_goal("0.1,0.1")


def test_a_fitted_object_centres_the_campaign_prior_and_must_match_the_shape(tmp_path):
    from pushlab.commands.campaign import add_arguments, config_from_args

    fit = tmp_path / "rect1.json"
    fit.write_text(json.dumps({"model": "limit-surface", "shape": "rect1",
                               "params": {"mu_p": 0.14, "tau": 0.5, "cof_x": -0.002, "cof_y": 0.001}}))
    parser = argparse.ArgumentParser()
    add_arguments(parser)
    with pytest.raises(PushlabError, match="give --shape rect1"):
        config_from_args(parser.parse_args(["--out", "x.sqlite", "--params", str(fit)]))
    cfg = config_from_args(parser.parse_args(["--out", "x.sqlite", "--params", str(fit), "--shape", "rect1"]))
    cell = cfg.cells()[0]
    assert dict(cell.prior_centre) == {"mu_p": 0.14, "tau": 0.5, "cof_x": -0.002, "cof_y": 0.001}
    assert Cell.from_dict(cell.to_dict()) == cell
    plain = config_from_args(parser.parse_args(["--out", "x.sqlite", "--shape", "rect1"])).cells()[0]
    assert plain.hash != cell.hash and plain.trial_seed(0).entropy == cell.trial_seed(0).entropy

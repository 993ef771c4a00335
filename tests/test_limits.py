"""Every count and size has a documented bound, refused before anything is allocated with a message naming
the value and the limit; and the API refuses what it used to accept and get wrong."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pushlab.cli import main
from pushlab.control.stop_and_look import GOAL, run_experiment
from pushlab.errors import PushlabError
from pushlab.estimation import FilterConfig
from pushlab.geometry import MIN_AREA, Polygon, Pose
from pushlab.limits import MAX_BATCH, MAX_VERTICES
from pushlab.models.thesis import ThesisModel
from pushlab.params import ParamPrior, PhysicalParams
from pushlab.planning.planner import Planner, PlannerConfig
from pushlab.world import ModelWorld

BOX = Polygon.box(0.10, 0.15)
PRIOR = ParamPrior.table_4_2(0.10)
MEAN = PRIOR.mean()


def _refused(capsys, argv, needle) -> None:
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert needle in err, err
    assert len(err.strip().splitlines()) == 1, err


@pytest.mark.parametrize("argv, needle", [
    (["evaluate", "--data", "/nonexistent", "--model", "mujoco", "--mujoco-sample", "1000000000"],
     "--mujoco-sample must be between 1 and 10,000, got 1,000,000,000"),
    (["bench", "--repeats", "1000000000"], "--repeats must be between 1 and 1,000, got 1,000,000,000"),
    (["bench", "--mujoco-pushes", "1000000000"], "--mujoco-pushes must be between 1 and 10,000"),
    (["fit", "--data", "/nonexistent", "--shape", "rect1", "--out", "x.json", "--pushes", "10000000"],
     "--pushes must be between 1 and 100,000"),
])
def test_cli_counts_are_bounded(capsys, argv, needle):
    _refused(capsys, argv, needle)


def test_cli_help_says_the_bounds(capsys):
    with pytest.raises(SystemExit):
        main(["bench", "--help"])
    assert "1 to 1000" in capsys.readouterr().out


@pytest.mark.parametrize("make, needle", [
    (lambda: PRIOR.sample(np.random.default_rng(0), 10**12), "parameter samples n must be between 1 and 10,000"),
    (lambda: PlannerConfig(samples=10**9), "PlannerConfig.samples must be between 1 and 10,000"),
    (lambda: PlannerConfig(num_locations=10**6), "PlannerConfig.num_locations must be between 1 and 1,000"),
    (lambda: FilterConfig(particles=10**10), "FilterConfig.particles (the filter needs at least 10) must be"),
    (lambda: Polygon(np.random.default_rng(0).normal(size=(10**6, 2))),
     f"the number of vertices must be between 0 and {MAX_VERTICES:,}, got 1,000,000"),
])
def test_api_counts_are_bounded_before_allocating(make, needle):
    with pytest.raises(PushlabError) as info:
        make()
    assert needle in str(info.value)


def test_a_rollout_beyond_the_batch_limit_is_refused_before_it_allocates():
    n = MAX_BATCH + 1
    starts = np.broadcast_to(np.array([-0.1, 0.0]), (n, 2))  # a view: the refusal must come before any copy
    with pytest.raises(PushlabError, match="beyond the limit of 10,000,000 a call"):
        ThesisModel().rollout(BOX, np.zeros((1, 3)), starts, 0.0, 0.05, MEAN)


def test_min_area_is_the_documented_square_centimetre():
    assert MIN_AREA == pytest.approx(1e-4)
    with pytest.raises(PushlabError, match="degenerate"):
        Polygon.box(0.001, 0.001)
    assert Polygon.box(0.011, 0.011).area > MIN_AREA


@pytest.mark.parametrize("make, error, needle", [
    (lambda: Polygon(np.zeros((0, 2))), PushlabError, "needs at least 3 distinct vertices, got 0"),
    (lambda: Polygon(np.array([[0, 0], [0.1, 0], [0, 0.1]], complex)), PushlabError, "must be real numbers"),
    (lambda: PhysicalParams(0.5 + 1j, 0.5, 0.5, 0.2, 0, 0), PushlabError, "mu_s must be real numbers"),
    (lambda: ThesisModel().rollout(BOX, np.zeros((1, 3), complex), [[-0.1, 0]], 0.0, 0.05, MEAN), PushlabError,
     "poses must be real numbers"),
    (lambda: PRIOR.sample(5, 3), TypeError, "rng must be a numpy.random.Generator"),
    (lambda: Planner(BOX, PRIOR, PlannerConfig(), rng=7), TypeError, "rng must be a numpy.random.Generator"),
    (lambda: ModelWorld.sample(BOX, PRIOR, np.random.default_rng(0), sigma_xy=-0.01), PushlabError,
     "sigma_xy and sigma_theta must be finite and >= 0"),
])
def test_the_api_refuses_what_it_used_to_get_wrong(make, error, needle):
    with pytest.raises(error, match=needle.replace("(", r"\(").replace(")", r"\)")):
        make()


@pytest.mark.parametrize("kwargs, error, needle", [
    ({"max_pushes": -1}, PushlabError, "max_pushes must be between 1 and 1,000, got -1"),
    ({"tolerance": math.nan}, PushlabError, "tolerance must be a finite distance > 0, got nan"),
    ({"goal": Pose(50.0, 0.0, 0.0)}, PushlabError, "m from the object: at most 2 m allowed"),
    ({"mean_params": {"mu_s": 0.5}}, TypeError, "mean_params must be a PhysicalParams"),
])
def test_run_experiment_refuses_bad_settings(kwargs, error, needle):
    world = ModelWorld.sample(BOX, PRIOR, np.random.default_rng(0))
    planner = Planner(BOX, PRIOR, PlannerConfig(samples=5), rng=np.random.default_rng(1))
    with pytest.raises(error, match=needle):
        run_experiment(world, planner, kwargs.pop("goal", GOAL), **{"mean_params": MEAN, **kwargs})


def test_predict_refuses_another_shapes_fit(tmp_path, capsys):
    fit = tmp_path / "rect1.json"
    fit.write_text('{"shape": "rect1", "params": {"mu_p": 0.2, "tau": 0.5, "cof_x": 0.0, "cof_y": 0.0}}')
    _refused(capsys, ["predict", "--model", "limit-surface", "--shape", "box:0.10x0.15", "--pose", "0,0,0",
                      "--from", "-0.10,0", "--to", "-0.01,0", "--params", str(fit)], "fits the object 'rect1'")


@pytest.mark.parametrize("argv, needle", [
    (["campaign", "--out", "x" * 300, "--trials", "1"], "bytes is too long"),
    (["campaign", "--out", "c.sqlite", "--materials", "paper,,rubber"], "material list 'paper,,rubber' has an empty"),
    (["campaign", "--out", "c.sqlite", "--methods", "baseline,"], "method list 'baseline,' has an empty item"),
    (["campaign", "--out", "c.sqlite", "--threads", "1000000000"], "--threads must be between 1 and 256"),
    (["fit", "--data", "/nonexistent", "--shape", "rect1", "--out", "f.json", "--seed", "-1"],
     "--seed must be between 0 and"),
    (["predict", "--model", "thesis", "--shape", "box:0.10x0.15", "--pose", "0,0,0", "--from", "-0.10,0", "--to",
      "-0.01,0", "--params", "tau=1,tau=0"], "parameter tau given twice"),
    (["predict", "--model", "thesis", "--shape", "box:0.10x0.15", "--shapes-file", "/nonexistent.json", "--pose",
      "0,0,0", "--from", "-0.10,0", "--to", "-0.01,0"], "/nonexistent.json: file not found"),
])
def test_the_hostile_pass_findings_are_refused(tmp_path, monkeypatch, capsys, argv, needle):
    monkeypatch.chdir(tmp_path)
    _refused(capsys, argv, needle)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("make, error, needle", [
    (lambda: PlannerConfig(model="nosuch"), PushlabError, "unknown model 'nosuch'"),
    (lambda: ThesisModel().rollout(BOX, np.zeros((1, 3)), [[-0.1, 0]], 0.0, 0.05, {"mu_s": 1}), TypeError,
     "params must be a PhysicalParams"),
])
def test_the_api_refuses_unknown_models_and_untyped_params(make, error, needle):
    with pytest.raises(error, match=needle):
        make()


def test_docs_limits_table_says_the_constants():
    from pathlib import Path

    from pushlab import limits
    from pushlab.control import stop_and_look
    from pushlab.experiments import runner
    from pushlab.models import base

    rows = {}
    for line in (Path(__file__).resolve().parents[1] / "docs" / "limits.md").read_text().splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) >= 3 and (cells[0].startswith("`MAX_") or cells[0] in ("`MIN_AREA`", "`DASK_CONNECT_TIMEOUT`")):
            rows[cells[0].strip("`")] = cells[1]
    constants = {name: getattr(limits, name) for name in dir(limits) if name.startswith("MAX_") and name != "MAX_SEED"}
    constants |= {"MIN_AREA": MIN_AREA,
                  "MAX_PUSH_DISTANCE": base.MAX_PUSH_DISTANCE, "MAX_COORDINATE": base.MAX_COORDINATE,
                  "MAX_GOAL_DISTANCE": stop_and_look.MAX_GOAL_DISTANCE,
                  "DASK_CONNECT_TIMEOUT": runner.DASK_CONNECT_TIMEOUT}
    shown = {name: f"{v:,}" if isinstance(v, int) else f"{v:g}" for name, v in constants.items()}
    assert rows == shown

"""Bad input on the command line and through the Python API: one line naming the value, exit code 2,
checked before any long work, nothing written."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pushlab.cli import main
from pushlab.errors import PushlabError
from pushlab.geometry import Polygon, Pose
from pushlab.models.limit_surface import LimitSurfaceModel
from pushlab.models.thesis import ThesisModel
from pushlab.params import ParamPrior, PhysicalParams

PREDICT = ["predict", "--shape", "box:0.10x0.15", "--pose", "0,0,0", "--from", "-0.10,0"]
BOX = Polygon.box(0.10, 0.15)
MEAN = ParamPrior.table_4_2(0.10).mean()


def _refused(capsys, argv, needle) -> str:
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert needle in err, err
    assert len(err.strip().splitlines()) == 1, err
    return err


@pytest.mark.parametrize("model", ["thesis", "limit-surface"])
@pytest.mark.parametrize("extra, needle", [
    (["--to", "1e6,0"], "push distance 1e+06 m is outside the allowed [0, 1] m"),
    (["--to", "-0.01,0", "--params", "tau=5"], "tau must be a fraction in [0, 1], got 5.0"),
    (["--to", "-0.01,0", "--params", "mass=-0.2"], "mass must be a finite mass > 0 kg"),
    (["--to", "-0.01,0", "--params", "mu_s=-1"], "mu_s must be a finite friction coefficient >= 0"),
    (["--to", "-0.01,0", "--params", "mu_p=-1"], "mu_p must be"),
    (["--to", "-0.01,0", "--params", "cof_y=10"], "cof_x=0, cof_y=10 m lies outside the object"),
    (["--to", "-0.01,0", "--tip-radius", "-0.001"], "--tip-radius"),
])
def test_predict_refuses_long_pushes_and_unphysical_parameters(capsys, model, extra, needle):
    _refused(capsys, [*PREDICT, "--model", model, *extra], needle)


def test_predict_says_a_zero_length_push_moves_nothing(capsys):
    assert main([*PREDICT, "--model", "thesis", "--to", "-0.10,0"]) == 0
    out = capsys.readouterr().out
    assert "zero-length push" in out and "modes: \n" not in out
    assert "x 0.0000 m, y 0.0000 m, theta 0.00 deg" in out


@pytest.mark.parametrize("argv, needle", [
    (["demo", "--seed", "-1"], "--seed must be an integer >= 0, got -1"),
    (["evaluate", "--data", "/nonexistent", "--fit", "--seed", "-1"], "--seed must be an integer >= 0, got -1"),
    (["evaluate", "--data", "/nonexistent", "--model", "mujoco", "--mujoco-sample", "0"], "--mujoco-sample"),
    (["demo", "--pusher", "tip", "--arm-safe"], "--arm-safe needs --pusher panda"),
])
def test_negative_seeds_and_bad_counts_are_refused(capsys, argv, needle):
    _refused(capsys, argv, needle)


def test_demo_refuses_an_existing_file_or_an_unwritable_out_before_running(tmp_path, capsys):
    taken = tmp_path / "taken"
    taken.write_text("precious")
    _refused(capsys, ["demo", "--out", str(taken)], "is an existing file: expected a folder")
    assert taken.read_text() == "precious"
    _refused(capsys, ["demo", "--out", str(taken / "sub")], "cannot be created")
    # Neither call ran the experiment: it prints its header on stdout first.
    assert "pushlab demo:" not in capsys.readouterr().out


def test_evaluate_refuses_empty_mat_files(tmp_path, capsys):
    (tmp_path / "eval").mkdir()
    for name in ("abs_rect1_quadratic_v10.mat", "abs_rect1_poly4_v10.mat"):
        (tmp_path / "eval" / name).write_bytes(b"")
    (tmp_path / "shapes.json").write_text("{}")
    _refused(capsys, ["evaluate", "--data", str(tmp_path)], "not a valid MIT push eval .mat")


def test_version_and_every_default_in_help(capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["--version"])
    assert exit_info.value.code == 0
    assert capsys.readouterr().out.startswith("pushlab ")
    with pytest.raises(SystemExit):
        main(["campaign", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    for shown in ("trials per cell, 1 to 10,000 (default 10)", "(default: paper,acrylic,cotton,rubber)",
                  "(default: 0.04)", "(default 0,0)", "(default: local processes)"):
        assert shown in text


# --- the Python API --------------------------------------------------------------------------------

@pytest.mark.parametrize("kwargs, needle", [
    ({"tau": 1.5}, "tau must be a fraction in [0, 1]"),
    ({"tau": np.array([0.2, -0.1])}, "tau must be a fraction in [0, 1], got -0.1 (one of 2)"),
    ({"mass": 0.0}, "mass must be a finite mass > 0 kg"),
    ({"mu_p": np.nan}, "mu_p must be"),
    ({"cof_x": np.inf}, "cof_x must be a finite number of m"),
])
def test_physical_params_refuse_unphysical_values(kwargs, needle):
    values = {"mu_s": 0.3, "mu_p": 0.5, "tau": 0.5, "mass": 0.2, "cof_x": 0.0, "cof_y": 0.0, **kwargs}
    with pytest.raises(PushlabError, match=needle.replace("(", r"\(").replace(")", r"\)").replace("[", r"\[")):
        PhysicalParams(**values)


def test_pose_refuses_non_finite_values():
    with pytest.raises(PushlabError, match="pose must be finite"):
        Pose(0.0, math.nan, 0.0)


def _batch(n=3):
    poses = np.zeros((n, 3))
    starts = np.column_stack([np.full(n, -0.10), np.linspace(-0.02, 0.02, n)])
    return poses, starts, np.zeros(n), np.full(n, 0.05)


@pytest.mark.parametrize("model", [ThesisModel(), LimitSurfaceModel()], ids=["thesis", "limit-surface"])
@pytest.mark.parametrize("change, needle", [
    (lambda b: (b[0] * np.nan, *b[1:]), "poses must be finite"),
    (lambda b: (b[0], b[1] + np.inf, *b[2:]), "starts must be finite"),
    (lambda b: (*b[:2], b[2] + np.nan, b[3]), "directions must be finite"),
    (lambda b: (*b[:3], np.full(3, np.inf)), "distances must be finite"),
    (lambda b: (*b[:3], np.full(3, -0.01)), "push distance -0.01 m is outside the allowed"),
    (lambda b: (*b[:3], np.full(3, 2.0)), "push distance 2 m is outside the allowed [0, 1] m"),
    (lambda b: (b[0], b[1][:2], *b[2:]), "starts must have shape (3, 2)"),
    (lambda b: (b[0] + [1e300, 0, 0], *b[1:]), "pose positions must be within +-100 m, got 1e+300"),
    (lambda b: (b[0] + [0, 0, 1e308], *b[1:]), "pose angles must be within +-10000 rad"),
    (lambda b: (*b[:3], np.full(2, 0.05)), "distances must have shape (3,)"),
])
def test_rollout_refuses_bad_batches(model, change, needle):
    poses, starts, dirs, dists = change(_batch())
    with pytest.raises(PushlabError) as info:
        model.rollout(BOX, poses, starts, dirs, dists, MEAN)
    assert needle in str(info.value)


@pytest.mark.parametrize("model", [ThesisModel(), LimitSurfaceModel()], ids=["thesis", "limit-surface"])
def test_rollout_refuses_negative_tip_radius_wrong_params_and_outside_cof(model):
    poses, starts, dirs, dists = _batch()
    with pytest.raises(PushlabError, match="tip radius must be a finite number >= 0"):
        model.rollout(BOX, poses, starts, dirs, dists, MEAN, tip_radius=-0.005)
    with pytest.raises(PushlabError, match="params must hold 3 parameter sets"):
        model.rollout(BOX, poses, starts, dirs, dists, MEAN.as_arrays(2))
    with pytest.raises(PushlabError, match="lies outside the object"):
        model.rollout(BOX, poses, starts, dirs, dists, MEAN.with_values(cof_x=0.051))


def test_a_centre_of_friction_in_a_concavity_is_allowed_outside_the_hull_refused():
    # A U's support can put its centre of friction in the slot (the U's own centroid is near it), never
    # outside its convex hull.
    MEAN.with_values(cof_x=0.02, cof_y=0.0).check_cof_inside(U_SHAPE)
    with pytest.raises(PushlabError, match="convex hull"):
        MEAN.with_values(cof_x=0.051, cof_y=0.0).check_cof_inside(U_SHAPE)


@pytest.mark.parametrize("step", [0.0, -0.001, math.nan, math.inf, 1e-300])
def test_thesis_model_refuses_a_step_that_would_not_end(step):
    with pytest.raises(PushlabError, match="step must be in"):
        ThesisModel(step=step)


@pytest.mark.parametrize("model", [ThesisModel(), LimitSurfaceModel()], ids=["thesis", "limit-surface"])
def test_rollout_flags_pushes_that_start_inside(model):
    poses = np.zeros((3, 3))
    # Clear of the box; touching it exactly (tip radius 5 mm from the face at x = -0.05); 1 mm too deep.
    starts = np.array([[-0.10, 0.0], [-0.055, 0.0], [-0.054, 0.0]])
    out = model.rollout(BOX, poses, starts, np.zeros(3), np.full(3, 0.02), MEAN, tip_radius=0.005)
    assert out.starts_inside.tolist() == [False, False, True]


U_SHAPE = Polygon([[-0.05, -0.05], [0.05, -0.05], [0.05, -0.01], [0, -0.01], [0, 0.01], [0.05, 0.01], [0.05, 0.05],
                   [-0.05, 0.05]])  # m, a 2 cm slot: inside its walls a point lies far beyond the slot bottom's line


@pytest.mark.parametrize("shape", [BOX, Polygon([[-0.04, -0.03], [0.06, -0.02], [0.0, 0.05]]), U_SHAPE],
                         ids=["box", "triangle", "u"])
@pytest.mark.parametrize("tip_radius", [0.0, 0.005, 0.02])
def test_starts_inside_agrees_with_the_exact_signed_distance(shape, tip_radius):
    from pushlab.models.base import START_INSIDE_TOL, starts_inside

    rng = np.random.default_rng(3)
    n = 4000
    poses = np.column_stack([rng.uniform(-0.1, 0.1, (n, 2)), rng.uniform(-np.pi, np.pi, n)])
    starts = poses[:, :2] + rng.uniform(-0.12, 0.12, (n, 2))
    expected = [float(shape.signed_distance(Pose(*p).to_object(s))) < tip_radius - START_INSIDE_TOL
                for p, s in zip(poses, starts, strict=True)]
    got = starts_inside(shape, poses, starts, tip_radius)
    assert got.tolist() == expected and 0 < got.sum() < n


@pytest.mark.parametrize("argv, needle", [
    (["demo", "--method", "belief"], "--method belief plans on the posterior: it needs --estimator filter"),
    (["campaign", "--methods", "belief"], "method 'belief' plans on the posterior: it needs --estimator filter"),
    (["demo", "--calibration-offset", "0.2,0"], "calibration offset [0.2, 0.0] m: allowed |dx|, |dy| <= 0.05 m"),
    (["demo", "--calibration-offset", "abc"], "malformed --calibration-offset 'abc'"),
    (["campaign", "--calibration-offset", "0,1"], "calibration offset [0.0, 1.0] m"),
    (["demo", "--params", "missing.json"], "no such fitted-object file"),
    (["campaign", "--cof-offset", "0.04,0"], "cof_offset must be within a quarter of the box sides, got (0.04, 0.0)"),
])
def test_the_belief_options_refuse_bad_values_before_running(tmp_path, capsys, argv, needle):
    out = ["--out", str(tmp_path / ("r.sqlite" if argv[0] == "campaign" else "demo"))]
    _refused(capsys, argv + out, needle)
    assert not any(tmp_path.iterdir())  # nothing written

"""`pushlab fit` and the fitted-object file: writing, reading, and `predict --params OBJ.json`."""

from __future__ import annotations

import json

import numpy as np
import pytest

from pushlab.cli import main
from pushlab.errors import PushlabError
from pushlab.models.fitted import FIT_NAMES, fitted_params, read_fitted
from pushlab.params import ParamPrior
from tests.realdata.test_evaluate import _linked_data, needs_data

FITTED = {"model": "limit-surface", "shape": "rect1", "surface": "abs", "vel": 10,
          "params": {"mu_p": 0.15, "tau": 0.3, "cof_x": 0.004, "cof_y": -0.002}, "train_pushes": 50,
          "fit_error": {"pos_mm": 3.0, "angle_deg": 3.5, "pushes": 346}}


def _write(tmp_path, doc, name="obj.json"):
    path = tmp_path / name
    path.write_text(json.dumps(doc))
    return path


def test_fitted_params_replace_the_fitted_fields_only(tmp_path):
    mean = ParamPrior.table_4_2(0.09).mean()
    params = fitted_params(_write(tmp_path, FITTED), mean)
    for name in FIT_NAMES:
        assert getattr(params, name) == FITTED["params"][name]
    assert (params.mu_s, params.mass) == (mean.mu_s, mean.mass)


@pytest.mark.parametrize("doc", [{"params": {"mu_p": 0.2}}, {"params": {**FITTED["params"], "tau": -1.0}},
                                 {"params": {**FITTED["params"], "mu_p": "a lot"}}, [1, 2]])
def test_a_bad_fitted_file_is_refused_by_name(tmp_path, doc):
    path = _write(tmp_path, doc)
    with pytest.raises(PushlabError, match="obj.json"):
        read_fitted(path)


def test_predict_with_a_fitted_file_uses_its_values_and_tau_reading(tmp_path, capsys):
    path = _write(tmp_path, {**FITTED, "shape": "box:0.09x0.09"})  # a fit of the shape pushed (another is refused)
    push = ["--shape", "box:0.09x0.09", "--pose", "0,0,0", "--from", "-0.1,0.01", "--to", "0,0.01", "--json"]
    assert main(["predict", "--model", "limit-surface", *push, "--params", str(path)]) == 0
    fitted = json.loads(capsys.readouterr().out)["pose"]
    # The same push with the values given by hand to the model reading c = tau R.
    from pushlab.geometry import Polygon, Pose
    from pushlab.models import predict
    from pushlab.models.fitted import model_reading_tau
    from pushlab.push import Push

    params = fitted_params(path, ParamPrior.table_4_2(0.09).mean())
    pose, _ = predict(model_reading_tau("limit-surface"), Polygon.box(0.09, 0.09), Pose(0, 0, 0),
                      Push.from_points((-0.1, 0.01), (0.0, 0.01)), params)
    np.testing.assert_allclose(fitted, pose.as_array(), atol=1e-12)
    assert main(["predict", "--model", "limit-surface", *push]) == 0
    assert np.max(np.abs(np.array(json.loads(capsys.readouterr().out)["pose"]) - fitted)) > 1e-3
    assert main(["predict", "--model", "limit-surface", *push, "--params", str(tmp_path / "none.json")]) == 2
    assert "none.json" in capsys.readouterr().err


@needs_data
def test_fit_writes_the_object_and_beats_the_physics_defaults_on_the_other_pushes(tmp_path, capsys):
    from pushlab.realdata import evaluate as ev
    from pushlab.realdata import load_eval_dir
    from pushlab.shapes import read_shapes

    data = _linked_data(tmp_path, ("rect2",))
    out = tmp_path / "rect2.json"
    assert main(["fit", "--data", str(data), "--shape", "rect2", "--pushes", "40", "--out", str(out)]) == 0
    doc = read_fitted(out)
    assert set(doc) == {"model", "shape", "surface", "vel", "params", "train_pushes", "fit_error"}
    assert (doc["model"], doc["shape"], doc["surface"], doc["vel"], doc["train_pushes"]) == (
        "limit-surface", "rect2", "abs", 10, 40)
    assert doc["fit_error"]["pushes"] == 396 - 40
    # The physics defaults on the same held-out pushes do worse (rect2's torque is far from uniform's).
    group = load_eval_dir(data)[0]
    replay = ev.prepare(group, read_shapes(data / "shapes.json")["rect2"])
    order = np.random.default_rng([0, 3, *b"abs/rect2/10"]).permutation(len(group))
    test = np.sort(order[40:])
    model = ev.replay_model("limit-surface")
    assert (doc["fit_error"]["pos_mm"], doc["fit_error"]["angle_deg"]) == pytest.approx(
        ev.score(model, replay, doc["params"], test))
    default = ev.score(model, replay, ev.default_params(replay), test)
    assert doc["fit_error"]["angle_deg"] < default[1] - 1.0
    # Bad requests: one line, exit 2.
    assert main(["fit", "--data", str(data), "--shape", "rect2", "--vel", "20", "--out", str(out)]) == 2
    assert main(["fit", "--data", str(data), "--shape", "rect2", "--pushes", "396", "--out", str(out)]) == 2
    assert main(["fit", "--data", str(data), "--shape", "rect2", "--model", "magic", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 3 and "20 mm/s" in err[0] and "395" in err[1] and "magic" in err[2]

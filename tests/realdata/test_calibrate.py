"""`pushlab calibrate`: the engines' friction fitted to real pushes, written as a material file the world reads."""

from __future__ import annotations

import json

import numpy as np
import pytest

from pushlab.cli import main
from pushlab.errors import PushlabError
from pushlab.world.materials import get_material, read_material
from tests.realdata.test_evaluate import _linked_data, needs_data


def test_a_material_file_reads_back_and_bad_ones_are_named(tmp_path):
    good = tmp_path / "m.json"
    good.write_text(json.dumps({"name": "steel", "mass": 1.5, "mu_s": 0.2, "mu_p": 0.15, "support": "grid",
                                "calibration": {"engine": "mujoco"}}))
    m = get_material(str(good))
    assert (m.name, m.mass, m.mu_s, m.mu_p, m.support) == ("steel", 1.5, 0.2, 0.15, "grid")
    bad = tmp_path / "bad.json"
    for text, match in (("{", "cannot read"), ('{"name": "x"}', "must be a JSON object with"),
                        ('{"name": "x", "mass": 1, "mu_s": -1, "mu_p": 0.1, "support": "grid"}', "mu_s in"),
                        ('{"name": "x", "mass": 1, "mu_s": 0.3, "mu_p": 0.1, "support": "legs"}', "support")):
        bad.write_text(text)
        with pytest.raises(PushlabError, match=match):
            read_material(bad)
    with pytest.raises(PushlabError, match="cannot read"):
        get_material(str(tmp_path / "missing.json"))


def test_bad_calibrate_arguments_exit_2_and_write_nothing(tmp_path, capsys):
    out = tmp_path / "m.txt"
    assert main(["calibrate", "--data", str(tmp_path), "--engine", "mujoco", "--out", str(out)]) == 2
    assert ".json" in capsys.readouterr().err and not out.exists()
    with pytest.raises(SystemExit) as stop:
        main(["calibrate", "--data", str(tmp_path), "--engine", "ode", "--out", str(tmp_path / "m.json")])
    assert stop.value.code == 2 and "ode" in capsys.readouterr().err


def test_a_setting_replaces_the_best_only_by_a_clear_paired_gain():
    from pushlab.realdata.calibrate import better

    rng = np.random.default_rng(0)
    base = rng.uniform(2.0, 12.0, 40)  # per-push objectives of the incumbent
    assert better(base - 1.0 + rng.normal(0, 0.3, 40), base)  # 1 better on every push, small noise
    assert not better(base - 0.1 + rng.normal(0, 3.0, 40), base)  # a little better on average, noisy
    assert not better(base + 1.0, base)


@needs_data
def test_calibration_picks_the_better_setting_and_evaluate_replays_the_file(tmp_path, capsys, monkeypatch):
    import pushlab.realdata.calibrate as cal

    monkeypatch.setattr(cal, "MU_P_GRID", (0.0, 0.25))  # a frictionless tip cannot be the better one
    monkeypatch.setattr(cal, "MU_S_GRID", (0.25,))
    data = _linked_data(tmp_path, ("rect1",), vel=20)  # 20 mm/s: half the simulated time of 10
    out = tmp_path / "cal.json"
    assert main(["calibrate", "--data", str(data), "--engine", "pybullet", "--out", str(out), "--train-sample", "1",
                 "--test-sample", "1", "--speed", "20", "--json"]) == 0
    record = json.loads(capsys.readouterr().out)
    assert [(s["mu_p"], s["mu_s"]) for s in record["search"]] == [(0.0, 0.25), (0.25, 0.25)]  # the grid's order
    best = min(record["search"], key=lambda s: s["pos_mm"] + s["angle_deg"])
    assert (record["mu_p"], record["mu_s"]) == (best["mu_p"], best["mu_s"])
    assert record["train_pushes"] == 1 and record["test_pushes"] == 1
    material = read_material(out)
    assert material.mu_p == record["mu_p"] and material.name == "steel-on-abs-pybullet"
    # evaluate --material replays the file's engine with it: the held-out push is the same one.
    assert main(["evaluate", "--data", str(data), "--fit", "--model", "pybullet", "--mujoco-sample", "1", "--speed",
                 "20", "--material", str(out), "--json"]) == 0
    rows = {r["model"]: r for r in json.loads(capsys.readouterr().out)["rows"] if r["shape"] == "rect1"}
    assert rows["pybullet"]["pushes"] == 1
    assert np.isclose(rows["pybullet"]["pos_mm"], record["after"]["pos_mm"])

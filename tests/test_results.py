"""pushlab.results: a store and a demo's experiment.json as trials and pushes DataFrames with the
documented schema; the report's per-cell table comes from them."""

import json

import pytest

from pushlab import __version__, results
from pushlab.errors import PushlabError
from pushlab.outputs import UNITS
from tests.experiments.helpers import FAST, run_cli


@pytest.fixture(scope="module")
def store(tmp_path_factory):
    path = tmp_path_factory.mktemp("results") / "r.sqlite"
    assert run_cli("campaign", "--out", str(path), "--trials", "2", "--materials", "paper,acrylic", "--methods",
                   "sampling", "--costs", "distance", "--workers", "1", *FAST) == 0
    return path


def check_schema(r: results.Results):
    assert list(r.trials.columns) == list(results.TRIAL_COLUMNS)
    assert list(r.pushes.columns) == list(results.PUSH_COLUMNS)
    for frame, schema in ((r.trials, results.TRIAL_COLUMNS), (r.pushes, results.PUSH_COLUMNS)):
        wrong = {name: str(frame[name].dtype) for name, (dtype, _, _) in schema.items() if frame[name].dtype != dtype}
        assert not wrong


def test_a_store_loads_as_trials_and_pushes(store):
    r = results.load(store)
    check_schema(r)
    assert len(r.trials) == 4 and sorted(r.trials.material.unique()) == ["acrylic", "paper"]
    assert len(r.pushes) == r.trials.pushes.sum() == sum(len(t["record"]["pushes"]) for t in r.records)
    assert r.meta["units"] == UNITS and all(t["pushlab"] == __version__ for t in r.records)
    for (_, row), rec in zip(r.trials.iterrows(), r.records, strict=True):
        assert row.final_true_distance == rec["record"]["final_true_distance"]
        assert [row.start_x, row.start_y, row.start_theta] == rec["record"]["start_true"]
    first = r.records[0]["record"]["pushes"][0]
    push = r.pushes.iloc[0]
    assert [push.true_x, push.true_y, push.true_theta] == first["true"]
    assert push.direction == first["push"]["direction"] and push.modes == " > ".join(first["states"])


def test_the_report_counts_every_cell_from_the_trials_table(store):
    from pushlab.experiments.report import build

    cells = build(store)["effects"]["cells"]
    by_material = {row[0]: row for row in cells["rows"]}
    frame = results.load(store).trials
    for material, row in by_material.items():
        mine = frame[frame.material == material]
        assert row[cells["columns"].index("trials")] == len(mine) == 2
        assert row[cells["columns"].index("pushes")] == pytest.approx(mine.pushes.mean())


def test_a_demo_writes_its_configuration_and_units_and_loads(tmp_path, capsys):
    out = tmp_path / "demo"
    assert run_cli("demo", "--out", str(out), "--seed", "1", "--material", "rubber") == 0
    capsys.readouterr()
    document = json.loads((out / "experiment.json").read_text())
    assert document["pushlab"] == __version__ and document["units"] == UNITS
    assert document["config"]["material"] == "rubber" and document["config"]["seed"] == 1
    r = results.load(out)
    check_schema(r)
    assert len(r.trials) == 1 and r.trials.material[0] == "rubber" and r.trials.source[0] == "demo"
    assert len(r.pushes) == len(document["pushes"]) == r.trials.pushes[0]
    assert r.pushes.true_theta.tolist() == [p["true"][2] for p in document["pushes"]]  # radians, as stored


def test_what_is_not_a_result_is_refused_naming_it(tmp_path):
    other = tmp_path / "other.json"
    other.write_text('{"pose": [0, 0, 0]}')
    with pytest.raises(PushlabError, match="not a pushlab experiment.json"):
        results.load(other)
    with pytest.raises(PushlabError, match="no experiment.json"):
        results.load(tmp_path)
    with pytest.raises(PushlabError, match="no result store"):
        results.load(tmp_path / "missing.sqlite")

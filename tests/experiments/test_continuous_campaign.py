"""campaign --controller: the continuous MPC's trials on the stop-and-look trials' starts, and the report's table
that compares them."""

import json
import math

import pytest

from pushlab.experiments import tables
from pushlab.experiments.config import CampaignConfig
from pushlab.experiments.outcomes import final_poses
from pushlab.experiments.report import build
from pushlab.experiments.trial import run_trial
from tests.experiments.helpers import FAST, run_cli, stored_records


def test_the_mpc_cells_are_one_a_material_with_the_other_cells_world_codes():
    both = CampaignConfig(materials=("paper", "rubber"), methods=("mean", "mpc"), costs=("distance",)).cells()
    mpc = [c for c in both if c.method == "mpc"]
    assert [c.material for c in mpc] == ["paper", "rubber"]
    assert all(c.cost is None and c.push_distances == () for c in mpc)
    by_material = {c.material: c for c in both if c.method == "mean"}
    assert all(c.world_code == by_material[c.material].world_code for c in mpc)  # the same starts
    assert len({c.hash for c in both}) == len(both)


# A disc of 48 sides: every normal passes through its centre, so no face of it can steer it.
DISC = "polygon:" + ",".join(f"{0.05 * math.cos(k * math.pi / 24):.5f},{0.05 * math.sin(k * math.pi / 24):.5f}"
                             for k in range(48))


@pytest.mark.parametrize("extra, word", [(["--pusher", "panda"], "panda"), (["--task", "around"], "--scene"),
                                         (["--shape", DISC], "no face one contact can steer")])
def test_the_continuous_controller_refuses_what_it_cannot_push_with_one_line(tmp_path, capsys, extra, word):
    code = run_cli("campaign", "--out", str(tmp_path / "r.sqlite"), "--controller", "mpc", *FAST, *extra)
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1 and word in err
    assert not (tmp_path / "r.sqlite").exists()


def test_a_continuous_trial_starts_where_its_stop_and_look_twin_does_and_repeats_with_its_seed():
    cells = CampaignConfig(materials=("cotton",), methods=("mean", "mpc"), costs=("distance",), world="model",
                           samples=5, max_pushes=8).cells()
    look, cont = (next(c for c in cells if c.method == m).to_dict() for m in ("mean", "mpc"))
    a, b = run_trial(cont, 1), run_trial(look, 1)
    assert a["record"]["start_true"] == b["record"]["start_true"]
    assert a["record"]["controller"] == "mpc" and a["record"]["pushes"] == []
    assert final_poses(a["record"])[1] == a["record"]["final_true"] != a["record"]["start_true"]
    assert a["record"]["final_true_distance"] < 0.03 and a["record"]["sim_time_s"] > 1.0
    assert run_trial(cont, 1)["record"] == a["record"]


def test_the_report_compares_the_two_loops_on_the_same_starts(tmp_path):
    out = tmp_path / "r.sqlite"
    assert run_cli("campaign", "--out", str(out), "--controller", "both", "--methods", "mean", "--costs",
                   "distance", "--materials", "paper", "--trials", "2", "--workers", "1", *FAST) == 0
    records = stored_records(out)
    assert len(records) == 4
    data = build(out)
    table = data["effects"]["continuous"]
    rows = {(r[0], r[1]): r for r in table["rows"]}
    assert rows[("overall", "mpc")][2] == rows[("overall", "mean")][2] == 2
    assert rows[("overall", "mpc")][3] == 1.0  # both continuous runs truly within 0.03
    assert all(t["cell"]["method"] != "mpc" for t in tables.physics(data["trials"]))  # Chapter 4's tables: not mpc
    assert json.dumps(table)  # JSON-ready, as report --json prints it

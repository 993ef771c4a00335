import json
import re

from helpers import FAST, run_cli

from pushlab.experiments.report import build, json_summary

TABLES = [f"4.{n}" for n in range(3, 20)]
OVERALL = {"trials", "success_003_true", "success_005_true", "success_003_perceived", "success_005_perceived",
           "mean_length", "abs_err_x_cm", "abs_err_y_cm", "abs_err_theta_deg", "mean_err_x_cm", "mean_err_y_cm",
           "mean_err_theta_deg"}


def test_report_has_every_table_and_figure(small_store, tmp_path, capsys):
    out = tmp_path / "report"
    assert run_cli("report", str(small_store), "--out", str(out), "--json") == 0
    summary = json.loads(capsys.readouterr().out)
    assert set(summary["overall"]) == OVERALL
    assert 0.0 <= summary["overall"]["success_005_true"] <= 1.0
    assert summary["overall"]["trials"] == 2 * 2 * 2 * 2  # methods x costs x materials x push-distance sets
    for number in TABLES:
        table = summary["tables"][number]
        assert table["columns"][:2] == ["group", "source"]
        sources = {row[1] for row in table["rows"]}
        assert {"ours", "ours (true pose)", "thesis"} <= sources, number
        assert all(len(row) == len(table["columns"]) for row in table["rows"])
    assert "push_distances" in summary["tables"]  # two push-distance sets: their effect is shown
    assert "cof_offset" not in summary["tables"]
    html = (out / "report.html").read_text()
    md = (out / "report.md").read_text()
    for number in TABLES:
        assert f"Table {number}:" in html and f"Table {number}:" in md
    for fig in ("Fig 4-4", "Fig 4-7", "Fig 4-8", "Fig 4-9", "Fig 4-10", "Fig 4-11", "Fig 4-12", "Fig 4-13",
                "Histograms"):
        assert fig in html, fig
    images = re.findall(r"src='data:image/png;base64,([A-Za-z0-9+/=]+)'", html)
    assert len(images) >= 12 and all(len(i) > 1000 for i in images)
    assert "src='figures" not in html  # self-contained
    assert "standard deviation" in html
    for name in re.findall(r"\]\((figures/[^)]+)\)", md):
        assert (out / name).stat().st_size > 0


def test_report_rows_match_the_thesis_numbers(small_store):
    tables = json_summary(build(small_store))["tables"]
    thesis = [r for r in tables["4.7"]["rows"] if r[1] == "thesis"][0]
    assert thesis[2:] == [152, 75, 0.4934, 112, 0.7368]
    base = [r for r in tables["4.19"]["rows"] if r[0] == "rubber" and r[1] == "thesis"][0]
    assert base[2:] == [10, 10, 1.0, 10, 1.0]
    ours = [r for r in tables["4.19"]["rows"] if r[0] == "overall (baseline)" and r[1] == "ours"][0]
    assert ours[2] == 2  # one baseline trial per material


def test_same_seed_same_numbers_other_seed_other_numbers(tmp_path):
    args = ["--trials", "2", "--materials", "cotton", "--methods", "sampling", "--costs", "distance",
            "--workers", "1", "--cof-offset", "0.004,0", *FAST]
    paths = []
    for name, seed in (("a", "5"), ("b", "5"), ("c", "6")):
        paths.append(tmp_path / f"{name}.sqlite")
        assert run_cli("campaign", "--out", str(paths[-1]), "--seed", seed, *args) == 0
    a, b, c = (json_summary(build(p)) for p in paths)
    assert a == b
    assert a["overall"] != c["overall"]
    assert "cof_offset" in a["tables"]


def test_report_of_a_missing_store_is_bad_input(tmp_path, capsys):
    assert run_cli("report", str(tmp_path / "none.sqlite"), "--out", str(tmp_path / "r")) == 2
    assert "no result store" in capsys.readouterr().err


def test_belief_campaign_reports_what_the_filter_learned(tmp_path, capsys):
    store, out = tmp_path / "belief.sqlite", tmp_path / "report"
    assert run_cli("campaign", "--out", str(store), "--trials", "2", "--materials", "paper,rubber", "--methods",
                   "belief", "--estimator", "filter", "--model", "thesis", "--costs", "distance", "--workers", "1",
                   "--calibration-offset", "0.01,0", *FAST) == 0
    capsys.readouterr()
    assert run_cli("report", str(store), "--out", str(out), "--json") == 0
    summary = json.loads(capsys.readouterr().out)
    table = summary["tables"]["belief_parameters"]
    assert [row[0] for row in table["rows"]] == ["overall", "paper", "rubber"]
    assert table["rows"][0][2] == 4 and len(table["rows"][0]) == len(table["columns"])
    for cell in table["rows"][0][3:]:
        assert cell["mean"] >= 0 and cell["sd"] > 0
    trials = build(store)["trials"]
    assert all(t["truth"]["offset_x"] == 0.01 for t in trials)
    assert all(p["belief"]["params"].keys() >= {"offset_x", "offset_y", "tau"} for t in trials
               for p in t["record"]["pushes"])
    assert "The belief: parameters over the pushes" in (out / "report.html").read_text()
    assert (out / "figures" / "belief_parameters.png").stat().st_size > 10_000

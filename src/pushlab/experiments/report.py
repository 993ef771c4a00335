"""The campaign report: Markdown (figures as PNG files beside it) and one self-contained HTML page.

The HTML embeds every figure as a base64 PNG, so the page is one file. Cells:
ours "mean ± sd" (sample standard deviation), the thesis's "mean ± value as
printed" (those look like variances); rates shown as percent.
"""

from __future__ import annotations

import base64
import html
from pathlib import Path

from pushlab.control.stop_and_look import GOAL_TOLERANCE
from pushlab.errors import PushlabError
from pushlab.experiments import belief_report as br
from pushlab.experiments import stats
from pushlab.experiments import tables as tb
from pushlab.experiments import thesis_numbers as tn
from pushlab.experiments.figures import all_figures
from pushlab.outputs import check_output_folder, staged_folder
from pushlab.results import load

SPREAD_NOTE = ("Our ± is one sample standard deviation; the thesis's ± values are as printed "
               "(they look like variances, not standard deviations).")


def fmt(value, column: str = "") -> str:
    """A table cell as text."""
    if value is None:
        return "–"
    if isinstance(value, dict):
        if value.get("mean") is None:
            return "–"
        spread = value.get("sd", value.get("pm_as_printed"))
        mark = "" if "sd" in value else " (printed)"
        return f"{value['mean']:.4f} ± {spread:.4f}{mark}" if spread is not None else f"{value['mean']:.4f}"
    if isinstance(value, bool):
        return str(value)
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return f"{100 * value:.2f} %" if column.startswith("rate") else f"{value:.4f}"
    return str(value)


def build(store_path) -> dict:
    """Everything the report shows, from a result store read by `pushlab.results.load`: meta, trials
    (the stored records), overall, tables, effect tables (the last, per cell, from the trials table)."""
    loaded = load(store_path)
    trials, meta = loaded.records, loaded.meta
    if not trials:
        raise PushlabError(f"{str(store_path)!r} holds no trials yet: nothing to report")
    tables = tb.build_tables(trials)
    effects = tb.effect_tables(trials)
    belief = br.parameter_table(trials)
    if belief is not None:
        effects["belief_parameters"] = belief
    continuous = tb.continuous_table(trials)
    if continuous is not None:
        effects["continuous"] = continuous
    effects["cells"] = cells_table(loaded.trials)
    return {"meta": meta, "trials": trials, "overall": tb.overall(trials), "tables": tables, "effects": effects,
            "terminations": tb.termination_table(trials)}


def json_summary(data: dict) -> dict:
    """The `--json` object: {"overall": {...}, "tables": {"4.3": {"columns", "rows"}, ...}} (+ effects)."""
    tables = {k: {"columns": v["columns"], "rows": v["rows"], "title": v["title"]} for k, v in data["tables"].items()}
    for k, v in data["effects"].items():
        tables[k] = {"columns": v["columns"], "rows": v["rows"], "title": v["title"]}
    tables["terminations"] = {k: data["terminations"][k] for k in ("columns", "rows", "title")}
    return {"overall": data["overall"], "tables": tables}


def _md_table(t: dict) -> str:
    cols = t["columns"]
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for row in t["rows"]:
        lines.append("| " + " | ".join(fmt(v, c) for v, c in zip(row, cols, strict=True)) + " |")
    return "\n".join(lines)


def _html_table(t: dict) -> str:
    cols = t["columns"]
    head = "".join(f"<th>{html.escape(c)}</th>" for c in cols)
    body = []
    for row in t["rows"]:
        cls = ' class="thesis"' if row[1] == "thesis" else ""
        body.append(f"<tr{cls}>" + "".join(f"<td>{html.escape(fmt(v, c))}</td>" for v, c in
                                             zip(row, cols, strict=True)) + "</tr>")
    return f"<table><thead><tr>{head}</tr></thead><tbody>{''.join(body)}</tbody></table>"


def _sections(data: dict):
    """(heading, table) in report order."""
    for number, t in data["tables"].items():
        yield f"Table {number}: {t['title']}", t
    for t in data["effects"].values():
        yield t["title"], t
    yield data["terminations"]["title"], data["terminations"]


CELL_KEYS = ["material", "method", "cost", "model", "estimator", "shape", "lookahead"]


def cells_table(trials) -> dict:
    """Every cell's outcome from the trials DataFrame (`pushlab.results`): trials, the share that stopped
    by machine termination, the share whose final true pose is within the goal tolerance, mean pushes
    and the mean final true distance (m)."""
    frame = trials.assign(true_within=trials.final_true_distance < GOAL_TOLERANCE)
    agg = frame.groupby(CELL_KEYS, dropna=False, sort=False).agg(
        trials=("reached", "size"), reached=("reached", "mean"), true_within=("true_within", "mean"),
        pushes=("pushes", "mean"), distance=("final_true_distance", "mean")).reset_index()
    return {"title": "Every cell (from pushlab.results.load's trials table)",
            "columns": [*CELL_KEYS, "trials", "rate reached (machine termination)",
                        f"rate final true distance < {GOAL_TOLERANCE}", "pushes", "final true distance (m)"],
            "rows": agg.astype(object).where(agg.notna(), None).values.tolist()}


def _pct(p) -> str:
    return "–" if p is None else f"{100 * p:.1f} %"


def _num(v, unit: str = "", digits: int = 2) -> str:
    return "–" if v is None else f"{v:.{digits}f}{unit}"


def overall_table(data: dict) -> dict:
    """The headline numbers of the physics-based trials beside the thesis's (Tables 4.3, 4.7, 4.11, 4.19),
    as a table {"title", "columns", "rows"} of text cells."""
    phys = tb.physics(data["trials"]) or data["trials"]
    base = tb.baseline(data["trials"])
    acc = {k: stats.accuracy(phys, k) for k in ("perceived", "true")}
    succ = {k: stats.success(phys, k) for k in ("perceived", "true")}
    bsucc = {k: stats.success(base, k) for k in ("perceived", "true")} if base else None
    length = {k: stats.length(phys, k)["length"]["mean"] for k in ("perceived", "true")}
    t3, t7, t11, t19 = tn.TABLE_4_3["overall"], tn.TABLE_4_7["overall"], tn.TABLE_4_11["overall"], \
        tn.TABLE_4_19["overall (baseline)"]

    def err(a):
        return " / ".join(_num(a[k]["mean"], unit) for k, unit in (("abs_x", " cm"), ("abs_y", " cm"),
                                                                    ("abs_theta", " deg")))

    def rates(s):
        return f"{_pct(s['rate_003'])} / {_pct(s['rate_005'])}"

    rows = [
        ["physics-based trials", str(len(phys)), str(len(phys)), str(t3["trials"])],
        ["abs. push error x / y / theta", err(acc["perceived"]), err(acc["true"]),
         f"{t3['abs_x'][0]:.2f} cm / {t3['abs_y'][0]:.2f} cm / {t3['abs_theta'][0]:.2f} deg"],
        ["success, final distance <= 0.03 / <= 0.05", rates(succ["perceived"]), rates(succ["true"]),
         f"{t7[2]:.1f} % / {t7[4]:.1f} %"],
        ["experiment length (pushes)", _num(length["perceived"]), _num(length["true"]), f"{t11[1][0]:.2f}"],
    ]
    if bsucc is not None:
        rows.append([f"baseline ({len(base)} trials): success <= 0.03 / <= 0.05", rates(bsucc["perceived"]),
                     rates(bsucc["true"]), f"{t19[2]:.1f} % / {t19[4]:.1f} %"])
    # With the belief filter the robot's final estimate is the posterior mean, not one scan.
    seen = "ours (believed pose)" if any(t["record"].get("estimator") == "filter" for t in phys) else \
        "ours (perceived pose)"
    return {"title": "Overall", "columns": ["", seen, "ours (true pose)", "thesis"], "rows": rows}


def summary_line(data: dict) -> str:
    """One sentence a reader sees first: how many trials, how many reached the goal, beside the thesis."""
    phys = tb.physics(data["trials"]) or data["trials"]
    s_true, s_seen = stats.success(phys, "true"), stats.success(phys, "perceived")
    return (f"{len(data['trials'])} trials stored ({len(phys)} physics-based). Within 0.05 of the goal at the "
            f"end: {_pct(s_seen['rate_005'])} by the perceived pose and {_pct(s_true['rate_005'])} by the true "
            f"pose; the thesis reports {tn.TABLE_4_7['overall'][4]:.1f} % (perceived, "
            f"{tn.TABLE_4_7['overall'][0]} trials).")


def _campaign_line(data: dict) -> str:
    c = data["meta"].get("campaign", {})
    keys = ("world", "pusher", "perception", "model", "estimator", "seed", "trials", "samples", "cof_offsets",
            "calibration_offsets", "push_distance_sets")
    return ", ".join(f"{k}={c[k]}" for k in keys if k in c)


def write_report(store_path, out_dir) -> dict:
    """Write report.md, report.html and figures/*.png into `out_dir`; returns the built data."""
    data = build(store_path)  # a refused store creates nothing
    out = check_output_folder(out_dir)
    with staged_folder(out) as stage:  # a report that cannot finish leaves nothing of it behind
        figures = _write_files(data, stage)
    data["figures"] = [(caption, out / path.relative_to(stage)) for caption, path in figures]
    return data


def _write_files(data: dict, out: Path) -> list[tuple[str, Path]]:
    """Write report.md, report.html and figures/*.png into `out`; returns the figures (caption, path)."""
    figdir = out / "figures"
    figures = all_figures(data["trials"], figdir)
    belief_fig = br.posterior_figure(data["trials"], figdir)
    if belief_fig is not None:
        figures.append(("The belief: parameters over the pushes, beside the truth", belief_fig))
    intro = [summary_line(data), f"Campaign: {_campaign_line(data)}.", SPREAD_NOTE,
             "Accuracy compares the predicted pose with the perceived one (as the thesis) and, in the "
             "'ours (true pose)' rows, with the simulator's true pose. Experiment length counts "
             "machine-terminated trials only (with the true pose: the pushes until it was first within 0.03)."]
    ov = overall_table(data)
    md = ["# Pushing with a physics-based model: Chapter 4 reproduced", "", *intro, "",
          "## Overall", "", _md_table(ov), ""]
    h = ["<!doctype html><html><head><meta charset='utf-8'><title>pushlab: Chapter 4 reproduced</title>",
         "<style>body{font-family:sans-serif;max-width:1200px;margin:2em auto;padding:0 1em}"
         "table{border-collapse:collapse;margin:0.5em 0 1.5em;font-size:13px}"
         "td,th{border:1px solid #bbb;padding:3px 7px;text-align:right}td:first-child,td:nth-child(2)"
         "{text-align:left}tr.thesis{background:#f3f0e6}.note{color:#555;font-size:13px}"
         ".summary{font-size:16px;background:#eef4fb;padding:0.6em 0.9em;border-left:4px solid #1f6fd1}"
         "table.overall td{text-align:left}table.overall td:last-child{background:#f3f0e6}"
         "img{max-width:100%;border:1px solid #ddd;margin:0.3em 0}</style></head><body>",
         "<h1>Pushing with a physics-based model: Chapter 4 reproduced</h1>",
         f"<p class='summary'>{html.escape(intro[0])}</p>"]
    h += [f"<p>{html.escape(s)}</p>" for s in intro[1:]]
    h.append("<h2>Overall</h2>" + _html_table(ov).replace("<table>", "<table class='overall'>", 1))
    md.append("## Tables")
    h.append("<h2>Tables</h2>")
    for heading, t in _sections(data):
        md += ["", f"### {heading}", "", _md_table(t)]
        h.append(f"<h3>{html.escape(heading)}</h3>{_html_table(t)}")
        if t.get("note"):
            md += ["", f"*{t['note']}*"]
            h.append(f"<p class='note'>{html.escape(t['note'])}</p>")
    md += ["", "## Figures"]
    h.append("<h2>Figures</h2>")
    for caption, path in figures:
        rel = path.relative_to(out)
        md += ["", f"### {caption}", "", f"![{caption}]({rel.as_posix()})"]
        b64 = base64.b64encode(path.read_bytes()).decode("ascii")
        h.append(f"<h3>{html.escape(caption)}</h3><img alt='{html.escape(caption)}' "
                 f"src='data:image/png;base64,{b64}'>")
    h.append("</body></html>")
    (out / "report.md").write_text("\n".join(md) + "\n", encoding="utf-8")
    (out / "report.html").write_text("\n".join(h) + "\n", encoding="utf-8")
    return figures

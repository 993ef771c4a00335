"""Every number of the documentation's results pages, from a run of the code: `make results`.

    python scripts/results.py run [NAME ...]   # run the commands, write docs/results/runs/NAME.json
    python scripts/results.py render           # write docs/results/NAME.md from those files

`run` executes each result's `pushlab` commands (the ones a reader would type), keeps their `--json`
output with the machine it ran on (CPU, cores, load average, Python, pushlab version, git commit,
date, wall time) in docs/results/runs/NAME.json. `render` turns those files into the Markdown pages,
so a page can only show what a stored run printed (`make docs` renders before it builds, and
tests/test_docs.py checks that the committed pages are the rendering of the committed runs).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from datetime import UTC, datetime
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "docs" / "results"
RUNS = RESULTS / "runs"
MIT_PUSH = os.environ.get("PUSHLAB_MIT_PUSH", str((ROOT.parent / "shared" / "data" / "mit-push").resolve()))
ALL_SHAPES = ("box:0.10x0.15", "rect1", "rect2", "rect3", "tri1", "tri2", "tri3", "ellip1", "ellip2", "ellip3",
              "hex", "butter")
TURN = ["--task", "turn", *[a for s in ALL_SHAPES for a in ("--shape", s)], "--methods", "sampling",
        "--costs", "distance", "--materials", "paper", "--trials", "5"]
FILTER_ROWS = (("none", "thesis", "sampling"), ("none", "limit-surface", "sampling"), ("filter", "thesis", "sampling"),
               ("filter", "limit-surface", "sampling"), ("filter", "thesis", "belief"),
               ("filter", "limit-surface", "belief"))

# name -> (title, what it shows, the commands; {tmp} is a scratch folder, {docs} docs/results, {images} docs/images)
SPECS = {
    "chapter4": ("Chapter 4 reproduced",
                 "The thesis's campaign: sampling and mean planning x distance and safety costs x four "
                 "materials, plus the baseline, 10 trials a cell, in the MuJoCo world (laser perception, "
                 "actuation noise, seed 0). Spreads are standard deviations. The simulated laser tracker is unbiased "
                 "with "
                 "the thesis's 1-2 cm / 1-5 deg error (section 3.1), so the perceived figures carry that noise; the "
                 "gap between the perceived and the true success is what the belief filter closes. Start poses and "
                 "noise depend on the world only, so every method's row sees the same trials.",
                 [["campaign", "--out", "{tmp}/ch4.sqlite"], ["report", "{tmp}/ch4.sqlite", "--out", "{tmp}/ch4",
                                                              "--json"]]),
    "turn": ("Any shape, a goal that turns",
             "Every MIT outline and the box pushed to (0.10 m, 0.10 m, 90 deg), the thesis's loop (sampling "
             "method, distance cost, stop on one scan), paper, 5 trials a shape.",
             [["campaign", "--out", "{tmp}/turn.sqlite", *TURN], ["report", "{tmp}/turn.sqlite", "--out",
                                                                 "{tmp}/turn", "--json"]]),
    "real-pushes": ("Real pushes",
                    "The models replay the MIT push dataset's pushes (every shape, 10 and 20 mm/s) with physics "
                    "defaults on all pushes, then fitted on a seeded half and scored on the other half. The dataset "
                    "holds each push in two files (beside its quadratic and its poly4 baseline prediction) and "
                    "evaluate replays both copies, so the push counts below are twice the distinct pushes.",
                    [["evaluate", "--data", MIT_PUSH, "--model", "all", "--json"],
                     ["evaluate", "--data", MIT_PUSH, "--model", "all", "--fit", "--figure",
                      "{docs}/learning_curve.png", "--json"]]),
    "demo": ("The demo's figure",
             "`make demo`'s experiment (paper box, seed 0) drawn into docs/images/demo/experiment.png for the "
             "README and the home page.",
             [["demo", "--out", "{images}/demo"]]),
    "obstacles-demo": ("The obstacle demo's figure",
                       "The around preset's demo (belief loop, paper box, seed 0) drawn into "
                       "docs/images/obstacles/experiment.png for docs/obstacles.md.",
                       [["demo", "--task", "around", "--method", "belief", "--estimator", "filter", "--out",
                         "{images}/obstacles"]]),
    "filter": ("The loop that learns",
               "The thesis's loop against the belief filter (`--estimator filter`), with the thesis model and the "
               "limit surface, planning on the prior's samples (`sampling`) or on the posterior's (`belief`): one "
               "campaign a row, the MuJoCo world, tip pusher, laser perception, seed 0, 4 materials x 10 trials, "
               "distance cost; every row sees the same 40 starts and the same noise.",
               [step for i, (estimator, model, method) in enumerate(FILTER_ROWS) for step in (
                   ["campaign", "--out", f"{{tmp}}/f{i}.sqlite", "--methods", method, "--estimator", estimator,
                    "--model", model, "--costs", "distance"],
                   ["report", f"{{tmp}}/f{i}.sqlite", "--out", f"{{tmp}}/f{i}", "--json"])]),
    "tracker": ("The tracker's error per shape",
                "The simulated laser tracker (`World.observe()`: 5 scans averaged) at random poses in the workspace, "
                "any heading, the tracker started 1 cm / 3 deg off; headings compared modulo each outline's "
                "rotational symmetry (a disc by position only).",
                [["python", "benchmarks/tracker_shapes.py", "--n", "50", "--seed", "1", "--json"]]),
    "speed": ("Speed",
              "`pushlab bench`: one planning step (101 candidates x 100 parameter samples) per model on one "
              "pinned core, rollouts/s against the scalar reference and the MuJoCo world, the belief filter's "
              "update; and the Gymnasium environments' steps/s (random actions, 10 s each).",
              [["bench", "--threads", "2", "--gym-seconds", "10", "--json"]]),
}


def machine() -> dict:
    """Where a run ran: CPU model, cores, the load average when it started, Python, pushlab, git commit."""
    cpu = platform.processor() or "unknown"
    try:
        cpu = next(line.split(":", 1)[1].strip() for line in Path("/proc/cpuinfo").read_text().splitlines()
                   if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    commit = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"], capture_output=True,
                            text=True).stdout.strip()
    dirty = subprocess.run(["git", "-C", str(ROOT), "status", "--porcelain", "--", "src"], capture_output=True,
                           text=True).stdout.strip()
    from pushlab import __version__

    return {"cpu": cpu, "cores": os.cpu_count(), "load_average": [round(v, 2) for v in os.getloadavg()],
            "python": platform.python_version(), "pushlab": __version__,
            "commit": commit + (" (with uncommitted changes in src/)" if dirty else ""),
            "date": datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC")}


def argv_of(command: list[str], tmp: str) -> list[str]:
    filled = [a.format(tmp=tmp, docs=RESULTS, images=RESULTS.parent / "images") for a in command]
    bin_dir = Path(sys.executable).parent
    return [sys.executable, *filled[1:]] if filled[0] == "python" else [str(bin_dir / "pushlab"), *filled]


def shown(command: list[str]) -> str:
    """The command as a reader types it (scratch paths as plain names)."""
    words = [a.replace("{tmp}/", "").replace("{docs}/", "docs/results/").replace("{images}/", "docs/images/")
             for a in command]
    words = ["../shared/data/mit-push" if w == MIT_PUSH else w for w in words]
    return " ".join(words) if words[0] == "python" else "pushlab " + " ".join(words)


def run(name: str) -> None:
    title, _, commands = SPECS[name]
    record = {"name": name, "machine": machine(), "steps": []}
    with tempfile.TemporaryDirectory() as tmp:
        for command in commands:
            t0 = time.perf_counter()
            out = subprocess.run(argv_of(command, tmp), capture_output=True, text=True, cwd=ROOT)
            if out.returncode != 0:
                sys.exit(f"{shown(command)} failed ({out.returncode}): {out.stderr.strip().splitlines()[-1:]}")
            lines = [ln for ln in out.stdout.splitlines() if ln.startswith("{")]
            record["steps"].append({"command": shown(command), "wall_s": round(time.perf_counter() - t0, 1),
                                    "output": json.loads(lines[-1]) if lines else None})
            print(f"results {name}: {shown(command)} ({record['steps'][-1]['wall_s']} s)", file=sys.stderr)
    RUNS.mkdir(parents=True, exist_ok=True)
    (RUNS / f"{name}.json").write_text(json.dumps(record, indent=1) + "\n")


# ---------------------------------------------------------------- rendering


def markdown_table(columns, rows) -> str:
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def header(record: dict) -> list[str]:
    title, about, _ = SPECS[record["name"]]
    m = record["machine"]
    lines = [f"# {title}", "", "<!-- written by scripts/results.py from docs/results/runs/"
             f"{record['name']}.json: do not edit; run `make results` -->", "", about, "", "```"]
    lines += [s["command"] for s in record["steps"]]
    lines += ["```", "", f"Ran {m['date']} on {m['cpu']}, {m['cores']} cores (load average {m['load_average'][0]} "
              f"at the start), Python {m['python']}, pushlab {m['pushlab']} at commit {m['commit']}; wall time "
              + ", ".join(f"{s['wall_s']:.0f} s" for s in record["steps"]) + ". Timings depend on the machine "
              "and its load: compare within one run.", ""]
    return lines


def render_report(record: dict, keys=None) -> list[str]:
    """The report's overall figures and its tables (those of `keys`, default all)."""
    from pushlab.experiments.report import fmt

    report = record["steps"][-1]["output"]
    ov = report["overall"]
    lines = ["## Overall", "", markdown_table(["figure", "value"], [[k, fmt(v, k)] for k, v in ov.items()]), ""]
    for key, t in report["tables"].items():
        if keys is not None and key not in keys:
            continue
        lines += [f"## {key}: {t['title']}" if key.startswith("4.") else f"## {t['title']}", "",
                  markdown_table(t["columns"], [[fmt(v, c) for v, c in zip(row, t["columns"], strict=True)]
                                                    for row in t["rows"]]), ""]
    return lines


def _mean_by(rows, keys) -> dict:
    """Push-weighted mean position (mm) and angle (deg) errors of the rows grouped by `keys`."""
    out: dict = {}
    for r in rows:
        k = tuple(r[x] for x in keys)
        n, pos, ang = out.get(k, (0, 0.0, 0.0))
        out[k] = (n + r["pushes"], pos + r["pos_mm"] * r["pushes"], ang + r["angle_deg"] * r["pushes"])
    return {k: (n, pos / n, ang / n) for k, (n, pos, ang) in out.items()}


def render_evaluate(record: dict) -> list[str]:
    lines = []
    for step in record["steps"]:
        res = step["output"]
        rows = res["rows"]
        models = list(dict.fromkeys(r["model"] for r in rows))
        groups = list(dict.fromkeys((r["surface"], r["vel"]) for r in rows))
        total = _mean_by(rows, ("surface", "vel", "model"))
        lines += [f"## {res['split']}", "", f"`{step['command']}`: mean final error, position mm / angle deg, "
                  "every shape (push-weighted).", ""]
        lines.append(markdown_table(["predictor", *[f"{s}, {v} mm/s ({total[(s, v, models[0])][0]} pushes)"
                                                    for s, v in groups]],
                                    [[m, *[f"{total[(s, v, m)][1]:.2f} / {total[(s, v, m)][2]:.2f}"
                                           if (s, v, m) in total else "–" for s, v in groups]] for m in models]))
        surface, vel = groups[0]
        per_shape = [r for r in rows if (r["surface"], r["vel"]) == (surface, vel)]
        shapes = list(dict.fromkeys(r["shape"] for r in per_shape))
        cell = {(r["shape"], r["model"]): r for r in per_shape}
        lines += ["", f"Per shape, {surface}, {vel} mm/s:", "",
                  markdown_table(["shape", *models], [[s, *[f"{cell[(s, m)]['pos_mm']:.2f} / "
                                                            f"{cell[(s, m)]['angle_deg']:.2f}" if (s, m) in cell
                                                            else "–" for m in models]] for s in shapes]), ""]
        if res.get("learning_curve"):
            lines += ["![learning curve](learning_curve.png)", "",
                      "The learning curve: test-half error against the number of training pushes per group.", ""]
    return lines


def render_speed(record: dict) -> list[str]:
    bench = record["steps"][0]["output"]
    rows = [[name, f"{bench['plan_ms'][name]:.2f}", f"{bench['plan_cpu_ms'][name]:.2f}",
             f"{bench['plan_ms_1000'][name]:.1f}", f"{bench['rollouts_per_s'][name]:,.0f}",
             f"{bench['speedup_vs_scalar'][name]:,.0f}", f"{bench['speedup_vs_mujoco'][name]:,.0f}",
             f"{bench['filter_ms'][name]:.2f}"] for name in bench["plan_ms"]]
    lines = ["## Planning and models", "",
             markdown_table(["model", "plan 101 x 100, wall ms", "cpu ms", f"101 x 1000 on {bench['threads']} threads, "
                             "ms", "rollouts/s", "x scalar reference", "x MuJoCo world",
                             "belief update, 1000 particles, ms"], rows), "",
             f"The scalar reference runs {bench['rollouts_per_s']['reference']:,.0f} rollouts/s and the MuJoCo "
             f"world {bench['rollouts_per_s']['mujoco']:.1f} pushes/s ({bench['notes']['mujoco']}).", "",
             "## Gymnasium environments", "",
             markdown_table(["environment", "options", "steps/s", "episodes", "steps"],
                            [[r["id"], r["options"], f"{r['steps_per_s']:.1f}", r["episodes"], r["steps"]]
                             for r in bench["gym"]]), "",
             "A vector environment's steps count every copy, gymnasium's autoreset steps included.", ""]
    return lines


def render_filter(record: dict) -> list[str]:
    rows = []
    for (estimator, model, method), step in zip(FILTER_ROWS, record["steps"][1::2], strict=True):
        ov = step["output"]["overall"]
        rows.append([estimator, model, method, f"{100 * ov['success_003_true']:.1f} %",
                     f"{100 * ov['success_003_perceived']:.1f} %", f"{ov['mean_length']:.2f}",
                     f"{ov['abs_err_x_cm']:.2f} / {ov['abs_err_y_cm']:.2f} / {ov['abs_err_theta_deg']:.1f}"])
    return [markdown_table(["estimator", "model", "method", "truly within 0.03", "perceived (believed) within 0.03",
                            "pushes", "push error x cm / y cm / theta deg (perceived)"], rows), ""]


def render_tracker(record: dict) -> list[str]:
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from tracker_shapes import HEADER, markdown_row

    return [*HEADER, *[markdown_row(r) for r in record["steps"][0]["output"]["rows"]], ""]


TURN_TABLES = ("4.3", "4.7", "4.11", "shape", "terminations")  # the turn task's page: no per-method tables
RENDER = {"filter": render_filter, "tracker": render_tracker, "chapter4": render_report,
          "turn": lambda record: render_report(record, TURN_TABLES), "real-pushes": render_evaluate,
          "speed": render_speed}


def render_page(name: str) -> str:
    record = json.loads((RUNS / f"{name}.json").read_text())
    return "\n".join(header(record) + RENDER[name](record)).rstrip() + "\n"


def render_schema() -> str:
    """The results schema page, from the column tables of `pushlab.results` (so it cannot drift)."""
    from pushlab import outputs, results

    lines = ["# The results schema", "", "<!-- written by scripts/results.py from pushlab.results: do not edit -->", "",
             f"`pushlab.results.load(PATH)` returns two pandas DataFrames with these columns, schema version "
             f"{results.SCHEMA_VERSION} (`pushlab.results.SCHEMA_VERSION`; a column's meaning never changes within "
             f"a version). Units: {outputs.UNITS}.", ""]
    for title, columns in (("trials: one row per trial", results.TRIAL_COLUMNS),
                           ("pushes: one row per push", results.PUSH_COLUMNS)):
        lines += [f"## {title}", "", markdown_table(["column", "dtype", "unit", "meaning"],
                                                    [[f"`{k}`", d, u or "-", m] for k, (d, u, m) in columns.items()]),
                  ""]
    return "\n".join(lines).rstrip() + "\n"


def render(docs: Path = RESULTS.parent) -> list[Path]:
    """Write a page per stored run into `docs`/results and the schema page into `docs`/reference; returns the
    pages written."""
    pages = {Path("reference", "schema.md"): render_schema()}
    pages.update({Path("results", f"{name}.md"): render_page(name) for name in RENDER
                  if (RUNS / f"{name}.json").exists()})
    for path, text in pages.items():
        (docs / path).parent.mkdir(parents=True, exist_ok=True)
        (docs / path).write_text(text)
    return [docs / path for path in pages]


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("action", choices=("run", "render"))
    p.add_argument("names", nargs="*", help=f"results to run (default all: {', '.join(SPECS)})")
    args = p.parse_args()
    if args.action == "run":
        for name in args.names or SPECS:
            if name not in SPECS:
                sys.exit(f"unknown result {name!r}: allowed {', '.join(SPECS)}")
            run(name)
    for path in render():
        print(f"wrote {path.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

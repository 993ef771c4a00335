"""The documentation's own snippets: every Python block of docs/ that is not an examples/ include runs
(or says why not, in a `<!-- not run: ... -->` line above it), every `$ pushlab ...` line prints the output
shown under it, and the committed generated pages are what scripts/results.py renders now."""

import importlib.util
import json
import re
import shlex
from pathlib import Path

import pytest

from pushlab.cli import main

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
BLOCK = re.compile(r"(<!-- not run: (?P<why>[^>]+) -->\n)?```python\n(?P<body>.*?)```", re.S)
PAGES = sorted(DOCS.rglob("*.md"))


def python_blocks():
    for page in PAGES:
        for m in BLOCK.finditer(page.read_text()):
            if "--8<--" not in m["body"]:
                yield page.relative_to(ROOT), m["why"], m["body"]


BLOCKS = list(python_blocks())


def test_the_docs_have_blocks_to_check():
    assert len(BLOCKS) >= 5 and any(why is None for _, why, _ in BLOCKS)


RUN_PAGES = sorted({page for page, why, _ in BLOCKS if why is None})


@pytest.mark.parametrize("page", RUN_PAGES, ids=str)
def test_python_blocks_run(page, monkeypatch):
    """A page's blocks run in order in one namespace, as a reader would type them."""
    shapes = ROOT.parent / "shared" / "data" / "mit-push" / "shapes.json"
    bodies = [body for p, why, body in BLOCKS if p == page and why is None]
    if any('parse_shape("butter")' in b for b in bodies) and not shapes.exists():
        pytest.skip(f"the MIT shapes file is not at {shapes}")
    monkeypatch.setenv("PUSHLAB_SHAPES", str(shapes))
    namespace = {"__name__": "__docs__"}
    for body in bodies:
        exec(compile(body, str(page), "exec"), namespace)


def test_every_not_run_block_names_its_reason():
    for page, why, _ in BLOCKS:
        assert why is None or len(why.split()) >= 4, f"{page}: say why a block is not run"


COMMANDS = [(page.relative_to(ROOT), m[1], m[2]) for page in PAGES
            for m in re.finditer(r"^\$ pushlab (.+)\n(.+)$", page.read_text(), re.M)]


@pytest.mark.parametrize("page, command, shown", COMMANDS, ids=lambda v: str(v)[:40])
def test_command_prints_what_the_docs_show(page, command, shown, capsys, tmp_path, monkeypatch):
    """A command shown with its output prints it; one shown with `pushlab CMD: error: ...` under it is
    refused with that one line on stderr, exit code 2 and nothing written."""
    monkeypatch.chdir(tmp_path)
    refused = shown.startswith("pushlab ") and ": error: " in shown
    assert main(shlex.split(command)) == (2 if refused else 0)
    captured = capsys.readouterr()
    if refused:
        assert captured.err.strip() == shown and not any(tmp_path.iterdir())
        return
    printed = captured.out.strip()
    assert (json.loads(printed) == json.loads(shown)) if shown.startswith("{") else printed == shown


def test_the_generated_pages_are_the_rendering_of_the_stored_runs(tmp_path):
    spec = importlib.util.spec_from_file_location("results_script", ROOT / "scripts" / "results.py")
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    written = script.render(tmp_path)
    assert written, "no page rendered"
    for path in written:
        committed = DOCS / path.relative_to(tmp_path)
        assert committed.read_text() == path.read_text(), f"{committed} differs from its rendering: `make docs`"


def test_the_control_figures_are_the_rendering_of_the_stored_runs():
    spec = importlib.util.spec_from_file_location("control_figures", ROOT / "scripts" / "control_figures.py")
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    page = DOCS / "control.md"
    assert script.BEGIN in page.read_text(), "docs/control.md has no figures: scripts/control_figures.py render"
    assert page.read_text() == script.render(page), "docs/control.md differs: scripts/control_figures.py render"

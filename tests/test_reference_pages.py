"""Every module of the library (not the command-line wrappers in pushlab.commands) has its page in the API
reference (docs/reference/*.md), so a new module cannot be left out of the documentation."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "src"
NOT_REFERENCED = {"pushlab.cli"}  # the command line: docs/commands.md


def test_every_library_module_is_in_the_reference():
    files = list((SRC / "pushlab").rglob("*.py"))
    modules = {".".join(p.relative_to(SRC).with_suffix("").parts) for p in files if p.name != "__init__.py"}
    packages = {".".join(p.parent.relative_to(SRC).parts) for p in files if p.name == "__init__.py"}
    library = {m for m in modules if not m.startswith("pushlab.commands.")} - NOT_REFERENCED
    referenced = set()
    for page in (ROOT / "docs" / "reference").glob("*.md"):
        referenced |= set(re.findall(r"^::: (pushlab[\w.]*)", page.read_text(), re.M))
    assert sorted(library - referenced) == []
    assert sorted(referenced - modules - packages) == []  # no page names a module that is gone

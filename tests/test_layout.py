"""The package's floors: every module's pushlab imports (at the top or inside functions) point to its own
floor or below, and no two modules import each other, however indirectly.

Floors, lowest first (a package's modules share its floor; `pushlab.x.y` belongs to `x`):
the vocabulary (errors, limits, outputs, geometry, params, push, shapes), models, perception, world,
estimation, planning, control and realdata, experiments, and the front ends (commands, cli, gym).
Within a floor, modules may import each other as long as no cycle forms.
"""

import ast
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src" / "pushlab"

FLOORS = [
    {"__init__", "errors", "limits", "outputs"},
    {"geometry", "params", "push", "shapes"},
    {"models"},
    {"perception"},
    {"world"},
    {"estimation"},
    {"planning"},
    {"control", "realdata"},
    {"experiments", "results"},
    {"commands", "cli", "gym"},
]
FLOOR = {room: i for i, rooms in enumerate(FLOORS) for room in rooms}


def module_name(path: Path) -> str:
    parts = path.relative_to(SRC.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def pushlab_imports(path: Path) -> set[str]:
    """The pushlab modules `path` imports: `from a.b import c` counts as a.b.c when that is a module."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("pushlab"):
            for alias in node.names:
                sub = f"{node.module}.{alias.name}"
                found.add(sub if sub in MODULES else node.module)
        elif isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name.startswith("pushlab")}
    return found


MODULES = {module_name(p): p for p in SRC.rglob("*.py")}
GRAPH = {name: pushlab_imports(path) - {name} for name, path in MODULES.items()}


def room(name: str) -> str:
    parts = name.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


def test_every_module_has_a_floor():
    assert {room(m) for m in MODULES} <= set(FLOOR), {room(m) for m in MODULES} - set(FLOOR)


@pytest.mark.parametrize("name", sorted(MODULES))
def test_nothing_imports_upward(name):
    if name == "pushlab":  # the package's front door re-exports the vocabulary
        return
    upward = sorted(dep for dep in GRAPH[name] if FLOOR[room(dep)] > FLOOR[room(name)])
    assert not upward, f"{name} (floor {room(name)}) imports upward: {upward}"


def find_cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Every back edge of a depth-first search over `graph`, as the cycle it closes."""
    state: dict[str, int] = {}
    cycles = []

    def visit(node, stack):
        state[node] = 1
        for dep in sorted(graph.get(node, ())):
            if dep not in graph:
                continue
            if state.get(dep) == 1:
                cycles.append(stack[stack.index(dep):] + [dep])
            elif dep not in state:
                visit(dep, stack + [dep])
        state[node] = 2

    for name in sorted(graph):
        if name not in state:
            visit(name, [name])
    return cycles


def test_no_import_cycle():
    assert not find_cycles(GRAPH)


def test_the_checks_see_what_they_look_for():
    """Function-level imports are read (the checks could otherwise pass vacuously), and a cycle is found."""
    assert "pushlab.realdata.evaluate" in GRAPH["pushlab.realdata.fit"]
    assert "pushlab.world.world" in GRAPH["pushlab.commands.demo"]
    assert find_cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == [["a", "b", "c", "a"]]

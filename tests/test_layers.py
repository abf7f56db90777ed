"""ialp's packages import downward only, and no module imports itself round a circle.

Layers, lowest first (a module may import its own layer's package and anything below):
errors < registry < pddl, llm, trace < tasks, facts < observation < augment < planner
< loop and world (beside each other: the loop drives a world) < bench and view < cli.
Imports inside functions count too: a lazy import is still a dependency.
"""

from __future__ import annotations

import ast
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src"

LAYERS = {
    "ialp": 0,
    "ialp.errors": 0,
    "ialp.registry": 1,
    "ialp.pddl": 2,
    "ialp.llm": 2,
    "ialp.trace": 2,
    "ialp.tasks": 3,
    "ialp.facts": 3,
    "ialp.observation": 4,
    "ialp.augment": 5,
    "ialp.grounding": 5,
    "ialp.planner": 6,
    "ialp.loop": 7,
    "ialp.world": 7,
    "ialp.sim": 7,
    "ialp.bench": 8,
    "ialp.view": 8,
    "ialp.settings": 9,
    "ialp.cli": 9,
    "ialp.cli_loop": 9,
    "ialp.cli_sim": 9,
    "ialp.cli_augment": 9,
    "ialp.cli_view": 9,
}
#: Same-layer imports across packages that the design allows.
BESIDE = {
    ("ialp.loop", "ialp.world"),
    ("ialp.cli_loop", "ialp.settings"),
    ("ialp.cli_sim", "ialp.cli_loop"),
    ("ialp.cli_augment", "ialp.cli_loop"),
    ("ialp.view", "ialp.bench"),  # the report reads the benchmarks' outputs with their readers
}


def _module(path: Path) -> str:
    parts = list(path.relative_to(SRC).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _imports() -> dict[str, set[str]]:
    out: dict[str, set[str]] = {}
    for f in sorted((SRC / "ialp").rglob("*.py")):
        mod = _module(f)
        deps: set[str] = set()
        for node in ast.walk(ast.parse(f.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                if node.module.startswith("ialp"):
                    deps.add(node.module)
            elif isinstance(node, ast.Import):
                deps |= {a.name for a in node.names if a.name.startswith("ialp")}
        out[mod] = deps - {mod}
    return out


def _unit(mod: str) -> str:
    """The layer unit of a module: its top-level ialp package or module."""
    parts = mod.split(".")
    return ".".join(parts[:2]) if len(parts) > 1 else parts[0]


def test_every_module_has_a_layer():
    missing = {_unit(m) for m in _imports()} - set(LAYERS)
    assert not missing, f"give these a layer in LAYERS: {sorted(missing)}"


def test_imports_go_downward_only():
    bad = []
    for mod, deps in _imports().items():
        a = _unit(mod)
        for dep in deps:
            b = _unit(dep)
            if a == b or b == "ialp":
                continue
            if LAYERS[b] > LAYERS[a] or (LAYERS[b] == LAYERS[a] and (a, b) not in BESIDE):
                bad.append(f"{mod} imports {dep}")
    assert not bad, "upward or sideways imports:\n" + "\n".join(sorted(bad))


def test_no_import_circles_between_modules():
    graph = _imports()
    modules = set(graph)

    def resolve(dep: str) -> str | None:
        while dep and dep not in modules:
            dep = dep.rpartition(".")[0]
        return dep or None

    edges = {m: {d for d in map(resolve, deps) if d and d != m} for m, deps in graph.items()}
    # a package's __init__ re-exporting its own modules is not a circle: drop package -> child
    edges = {m: {d for d in ds if not d.startswith(m + ".")} for m, ds in edges.items()}
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    circles: list[list[str]] = []
    counter = [0]

    def visit(v: str) -> None:  # Tarjan's strongly connected components
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in edges.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                circles.append(sorted(comp))

    for v in sorted(edges):
        if v not in index:
            visit(v)
    assert not circles, f"import circles: {circles}"

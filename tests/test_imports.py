"""No import cycle among mobicoop's modules: every import statement of the package (at
module level or inside a function, TYPE_CHECKING blocks excepted) read with ast, and the
module graph searched for a cycle."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import mobicoop

ROOT = Path(mobicoop.__file__).resolve().parent


def _modules() -> dict[str, Path]:
    out = {}
    for p in ROOT.rglob("*.py"):
        parts = p.relative_to(ROOT.parent).with_suffix("").parts
        name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        out[name] = p
    return out


def import_graph() -> dict[str, set[str]]:
    """module -> the package modules it imports."""
    mods = _modules()
    graph: dict[str, set[str]] = {}
    for name, path in mods.items():
        tree = ast.parse(path.read_text(encoding="utf-8"))
        typing_only = {
            id(n)
            for block in ast.walk(tree)
            if isinstance(block, ast.If) and "TYPE_CHECKING" in ast.unparse(block.test)
            for n in ast.walk(block)
        }
        package = name if path.name == "__init__.py" else name.rpartition(".")[0]
        deps: set[str] = set()
        for node in ast.walk(tree):
            if id(node) in typing_only:
                continue
            if isinstance(node, ast.Import):
                deps.update(a.name for a in node.names)
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    base = package.split(".")[: len(package.split(".")) - node.level + 1]
                    mod = ".".join(base + ([node.module] if node.module else []))
                else:
                    mod = node.module or ""
                for a in node.names:  # `from . import x` names a module
                    deps.add(f"{mod}.{a.name}" if f"{mod}.{a.name}" in mods else mod)
        graph[name] = {d for d in deps if d in mods and d != name}
    return graph


def find_cycle(graph: dict[str, set[str]]) -> list[str]:
    """One cycle of ``graph`` as [a, b, ..., a], or [] (depth-first search)."""
    state: dict[str, int] = {}  # 1 on the current path, 2 done
    path: list[str] = []

    def visit(v: str) -> list[str]:
        state[v] = 1
        path.append(v)
        for w in sorted(graph[v]):
            if state.get(w) == 1:
                return path[path.index(w) :] + [w]
            if w not in state and (cycle := visit(w)):
                return cycle
        path.pop()
        state[v] = 2
        return []

    for v in sorted(graph):
        if v not in state and (cycle := visit(v)):
            return cycle
    return []


def test_the_search_finds_a_cycle():
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": set()}) == ["a", "b", "c", "a"]
    assert find_cycle({"a": {"b"}, "b": set()}) == []


def test_the_graph_sees_function_level_imports():
    g = import_graph()
    assert "mobicoop.model.catalog" in g["mobicoop.record.results"]  # imported inside SimulationResult.system
    assert "mobicoop.controllers.base" in g["mobicoop.sim.simulator"]


def test_no_import_cycle_among_the_modules():
    assert find_cycle(import_graph()) == []


# the layers, lowest first: a module imports only from its own layer or the ones below.
# The package's shared utilities (errors, file reading and writing, environment and
# worker helpers) sit under every layer.
LAYERS = ["kernels", "model", "controllers", "record", "sim", "show", "scenario", "studies", "cli"]
ENTRY = {
    "scenario": "scenario",
    "config": "scenario",
    "plan": "scenario",
    "cli": "cli",
    "cli_args": "cli",
    "__main__": "cli",
}
UTILITIES = {"exceptions", "_reading", "outputs", "_env", "_procs", "_compile_notice", "_moved"}
# upward imports kept on purpose, each inside a function: (importer, imported, why)
UPWARD = {
    (
        "mobicoop.record.results",
        "mobicoop.show.plotting",
    ): "SimulationResult.plot_errors() and plot_trajectories()",
}


def layer_of(module: str) -> str:
    part = module.split(".")[1] if "." in module else ""
    if part in UTILITIES or not part:  # the package's __init__: lazy names only
        return "utilities"
    return ENTRY.get(part, part)


def test_layers_import_only_downward():
    rank = {name: i for i, name in enumerate(["utilities", *LAYERS])}
    upward = [
        (a, b)
        for a, deps in import_graph().items()
        for b in deps
        if rank[layer_of(b)] > rank[layer_of(a)] and (a, b) not in UPWARD
    ]
    assert upward == []
    assert {layer_of(m) for m in _modules()} == {"utilities", *LAYERS}


def test_the_former_flat_names_still_import():
    """``import mobicoop.simulator`` (and every other former flat name) gives the module at
    its new place, the same object, with a DeprecationWarning naming that place."""
    import importlib
    import sys
    import warnings

    from mobicoop._moved import MOVED

    assert {"simulator", "distribution", "paper", "results"} <= set(MOVED)
    for old, new in MOVED.items():
        sys.modules.pop(f"mobicoop.{old}", None)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            module = importlib.import_module(f"mobicoop.{old}")
        assert module is importlib.import_module(f"mobicoop.{new}")
        assert [str(w.message) for w in caught if w.category is DeprecationWarning] == [
            f"mobicoop.{old} moved to mobicoop.{new}; import it from there"
        ]
    with pytest.raises(ModuleNotFoundError):
        importlib.import_module("mobicoop.no_such_module")


def test_every_public_name_of_the_package_resolves():
    """Each name of ``mobicoop.__all__`` loads from the module the lazy table names (a
    table entry left at a module's former place fails here, and so would ``import *``)."""
    import importlib

    for name in mobicoop.__all__:
        assert getattr(mobicoop, name) is not None, name
    namespace: dict = {}
    exec("from mobicoop import *", namespace)  # noqa: S102 - the form a user's script has
    assert set(mobicoop.__all__) <= set(namespace)
    from mobicoop._moved import MOVED_NAMES

    assert set(MOVED_NAMES["mobicoop.kernels.distribution"]) == {"TorqueAwareSplit", "QPSplit", "qp_split"}
    assert set(MOVED_NAMES["mobicoop.model.description"]) == {"system_urdf", "arm_urdf"}
    for module, names in MOVED_NAMES.items():
        for old, new in names.items():
            with pytest.warns(DeprecationWarning, match=new):
                moved = getattr(importlib.import_module(module), old)
            assert moved is getattr(importlib.import_module(new), old)
        with pytest.raises(AttributeError, match="no_such_name"):
            _ = importlib.import_module(module).no_such_name

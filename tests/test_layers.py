"""The package's layers: each subpackage imports only what the dependency graph ``DEPENDS``
allows, no private name crosses modules, and no function-local import hides a circle (outside
the application layer, whose commands import lazily so that ``pinleg --help`` starts fast)."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "pinleg"

#: Modules every module may import: the package's foundation, free of robots and numerics.
FOUNDATION = {
    "pinleg._version",
    "pinleg.exceptions",
    "pinleg.types",
    "pinleg._api",
    "pinleg._optional",
    "pinleg._cache",
    "pinleg._parallel",
}

#: The allowed dependencies between the subpackages, as a graph: each subpackage and the
#: subpackages (beyond the foundation) it may import. An edge not listed here is a design
#: change: add it here, on purpose, and keep the graph acyclic (tested).
DEPENDS: dict[str, set[str]] = {
    "pinleg.numerics": set(),
    # closed forms from the papers, and the energy method (references/energy.py) on
    # pinleg's kinematics: never its dynamics, which they are the references for
    "pinleg.references": {"pinleg.kinematics", "pinleg.model", "pinleg.numerics"},
    "pinleg.model": {"pinleg.numerics"},
    "pinleg.kinematics": {"pinleg.model", "pinleg.numerics"},
    "pinleg.dynamics": {"pinleg.kinematics", "pinleg.model", "pinleg.numerics"},
    "pinleg.gait": set(),  # foot paths and loads: no robot
    "pinleg.control": {"pinleg.dynamics", "pinleg.kinematics", "pinleg.model", "pinleg.numerics"},
    "pinleg.optimize": {
        "pinleg.control",
        "pinleg.dynamics",
        "pinleg.kinematics",
        "pinleg.model",
        "pinleg.numerics",
    },
    "pinleg.analysis": {
        "pinleg.dynamics",
        "pinleg.gait",
        "pinleg.kinematics",
        "pinleg.model",
        "pinleg.numerics",
    },
    "pinleg.viz": {"pinleg.model"},  # a viewer shows a mechanism; nothing it computes
    "pinleg.studies": {
        "pinleg.analysis",
        "pinleg.control",
        "pinleg.dynamics",
        "pinleg.gait",
        "pinleg.kinematics",
        "pinleg.model",
        "pinleg.numerics",
        "pinleg.optimize",
        "pinleg.references",
    },
    "pinleg.app": {
        "pinleg.analysis",
        "pinleg.gait",
        "pinleg.kinematics",
        "pinleg.model",
        "pinleg.studies",
        "pinleg.viz",
    },
}


def group_of(module: str) -> str:
    """The foundation module or subpackage a module belongs to (``"pinleg"``: the package's
    own ``__init__``, which re-exports and may import anything)."""
    for name in sorted(FOUNDATION | set(DEPENDS), key=len, reverse=True):
        if module == name or module.startswith(name + "."):
            return name
    if module == "pinleg":
        return module
    raise AssertionError(f"{module} belongs to no subpackage: add it to DEPENDS")


def allowed(source: str, target: str) -> bool:
    """Whether a module of group ``source`` may import one of group ``target``."""
    if source == "pinleg" or target in FOUNDATION or target == source:
        return True
    if source in FOUNDATION:
        return False
    return target in DEPENDS[source]


def module_name(path: Path) -> str:
    rel = path.relative_to(PACKAGE.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def imports(tree: ast.Module, module: str, is_package: bool):
    """``(imported module, names, line, local)`` of every pinleg import in a module."""
    base = module if is_package else module.rpartition(".")[0]
    local_nodes = {
        id(n)
        for f in ast.walk(tree)
        if isinstance(f, ast.FunctionDef | ast.AsyncFunctionDef)
        for n in ast.walk(f)
    }
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            target = node.module or ""
            if node.level:
                pkg = base.split(".")[: len(base.split(".")) - node.level + 1]
                target = ".".join([*pkg, *([target] if target else [])])
            if target == "pinleg" or target.startswith("pinleg."):
                names = [a.name for a in node.names]
                yield target, names, node.lineno, id(node) in local_nodes
        elif isinstance(node, ast.Import):
            for a in node.names:
                if a.name.startswith("pinleg"):
                    yield a.name, [], node.lineno, id(node) in local_nodes


MODULES = sorted(PACKAGE.rglob("*.py"))


def test_every_module_has_a_layer():
    for path in MODULES:
        group_of(module_name(path))


def test_the_dependency_graph_is_acyclic():
    """A topological order exists (and the foundation imports nothing above it)."""
    done: set[str] = set()
    pending = dict(DEPENDS)
    while pending:
        ready = [g for g, deps in pending.items() if deps <= done]
        assert ready, f"a cycle among {sorted(pending)}"
        done |= set(ready)
        for g in ready:
            del pending[g]


def violations(path: Path) -> list[str]:
    """Every import of a module that breaks the layering rules, as messages."""
    module = module_name(path)
    if module == "pinleg":
        return []
    tree = ast.parse(path.read_text())
    own = group_of(module)
    app = own == "pinleg.app"
    out = []
    for target, names, line, local in imports(tree, module, path.name == "__init__.py"):
        where = f"{module}:{line}"
        effective = [f"pinleg.{n}" for n in names] if target == "pinleg" else [target]
        for t in effective:
            if not allowed(own, group_of(t)):
                out.append(
                    f"{where} imports {t}, not among what {own} may import "
                    "(tests/test_layers.py DEPENDS)"
                )
        if local and not app:
            out.append(f"{where}: function-local import of {target}")
        parent = module if path.name == "__init__.py" else module.rpartition(".")[0]
        for n in names:
            sibling = target == parent or target.rpartition(".")[0] == parent
            if n.startswith("_") and not n.startswith("__") and not sibling:
                out.append(f"{where} imports the private name {target}.{n}")
        parts = target.split(".")
        private = [k for k, part in enumerate(parts) if part.startswith("_")]
        if private and not module.startswith(".".join(parts[: private[0]])):
            out.append(f"{where} imports the private module {target} from outside its package")
    return out


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_imports_respect_the_layers(path):
    assert violations(path) == []


def test_the_checker_sees_each_kind_of_violation(tmp_path, monkeypatch):
    """The checker is not vacuous: each rule it enforces is seen to fire."""
    bad = tmp_path / "pinleg" / "model" / "bad.py"
    bad.parent.mkdir(parents=True)
    bad.write_text(
        "from pinleg import dynamics\n"
        "from pinleg.kinematics.assembly import _close\n"
        "from pinleg.dynamics._common import check_state\n"
        "def f():\n    from pinleg.model import mechanism\n"
    )
    monkeypatch.setattr(__import__(__name__), "PACKAGE", tmp_path / "pinleg")
    found = violations(bad)
    assert len(found) == 6, found  # three upward imports, one private name and module, one local


def test_the_graph_keeps_gait_and_viz_at_the_bottom():
    """gait plans foot paths and viz shows a mechanism: neither may reach for the dynamics."""
    assert not allowed("pinleg.gait", "pinleg.model")
    assert not allowed("pinleg.viz", "pinleg.dynamics")
    assert not allowed("pinleg.model", "pinleg.kinematics")
    assert allowed("pinleg.dynamics", "pinleg.kinematics")

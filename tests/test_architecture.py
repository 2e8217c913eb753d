"""The package's imports flow one way: geometry -> ... -> report, with plots beside it.

Every ``gearctrl/**/*.py`` is parsed with :mod:`ast`; every import, at module level and
inside functions (a lazy import is still an arrow), is mapped to the *layer* of the
module it names. A module may import only its own layer or layers below it, in the order
of :data:`LAYERS` (the flow of ``docs/architecture.md``):

    foundations < blocks < gear < mesh < gearbox, design < presets < growth < modal
    < identification < simulation < stability < signals < indicators < metrics
    < study, datasets < report < cli

``plot`` stands beside the flow: it may import any compute module, but no compute
module may import it; only ``report`` and ``cli`` (and the package's ``__init__``,
which re-exports everything) may. Exceptions are listed in :data:`ALLOWED` with the
reason for each; anything else fails.

A second rule: no module imports another module's private name (``from .x import _y``),
and private modules serve their own package only, except the stepping engine,
``gearctrl.simulation._engine``, whose modules (public names inside a private package)
``gearctrl.simulation`` and ``gearctrl.stability`` share.

A third rule: the module import graph (function-level imports included) has no cycle,
except through :data:`CYCLE_OK`, the one reasoned arrow that closes a circle.

The checkers are tested on synthetic sources, so the tests are known to fail on a real
back arrow or circle.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "gearctrl"

LAYERS: tuple[tuple[str, ...], ...] = (
    ("_validate", "_version", "_executor", "_warnings"),
    ("blocks",),
    ("gear",),
    ("mesh",),
    ("validation",),
    ("gearbox", "design"),
    ("presets",),
    ("growth",),
    ("modal",),
    ("identification",),
    ("simulation",),
    ("stability",),
    ("signals",),
    ("indicators",),
    ("metrics",),
    ("study", "datasets"),
    ("report",),
    ("cli", "__main__"),
)
"""Layers bottom-up; a module may import its own layer and those before it."""

BESIDE = "plot"
"""The figures: may import compute modules, imported only by :data:`PLOT_USERS`."""

PLOT_USERS = frozenset({"report", "cli", "__init__"})

ALLOWED: dict[tuple[str, str], str] = {
    ("gearbox", "simulation"): (
        "Gearbox.ltv() is a convenience that builds a simulation.GearboxLTV; the import "
        "is inside the method, so importing gearbox never loads the simulator"
    ),
}
"""Allowed arrows up the flow, (importer layer, imported layer) -> why."""

PRIVATE_OK: dict[str, frozenset[str]] = {
    "gearctrl.simulation._engine": frozenset({"simulation", "stability"}),
}
"""Private modules (or packages), and the layers outside their package allowed to import
them."""


def _rank() -> dict[str, int]:
    return {name: i for i, layer in enumerate(LAYERS) for name in layer}


def layer_of(module: str) -> str:
    """The layer of a dotted module name inside gearctrl (``gearctrl.mesh.crack`` -> mesh)."""
    parts = module.split(".")
    assert parts[0] == "gearctrl", module
    return parts[1] if len(parts) > 1 else "__init__"


def _module_name(path: Path, root: Path) -> str:
    rel = path.relative_to(root.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def imports_of(source: str, module: str, *, is_package: bool) -> list[tuple[str, str, int]]:
    """``(imported module, imported name or '', line)`` for every import of gearctrl.

    Relative imports are resolved against ``module``; ``from . import x`` yields the
    submodule ``module.x``. Imports under ``if TYPE_CHECKING:`` are annotations only and
    are skipped (they never run).
    """
    tree = ast.parse(source)
    skip: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            for sub in node.body:
                for inner in ast.walk(sub):
                    skip.add(id(inner))
    package = module if is_package else module.rpartition(".")[0]
    out = []
    for node in ast.walk(tree):
        if id(node) in skip:
            continue
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.split(".")[0] == "gearctrl":
                    out.append((alias.name, "", node.lineno))
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if target.split(".")[0] != "gearctrl":
                continue
            for alias in node.names:
                if node.module is None:  # from . import x: x is a submodule
                    out.append((f"{target}.{alias.name}", "", node.lineno))
                else:
                    out.append((target, alias.name, node.lineno))
    return out


def violations(sources: dict[str, tuple[str, bool]]) -> list[str]:
    """Every back arrow and private import in ``{module: (source, is_package)}``."""
    rank = _rank()
    bad = []
    for module, (source, is_package) in sorted(sources.items()):
        here = layer_of(module)
        for target, name, line in imports_of(source, module, is_package=is_package):
            there = layer_of(target)
            where = f"{module}:{line} imports {target}" + (f".{name}" if name else "")
            if there == here:
                pass
            elif there == BESIDE:
                if here not in PLOT_USERS:
                    bad.append(f"{where}: only {sorted(PLOT_USERS)} may import plot")
            elif here == BESIDE or here == "__init__":
                pass  # the figures and the re-exporting package sit beside the flow
            elif there == "__init__":
                bad.append(f"{where}: import the module, not the package's re-exports")
            elif rank[there] > rank[here] and (here, there) not in ALLOWED:
                bad.append(f"{where}: {here} sits below {there} in the flow")
            # private names: only inside their own module family
            if name.startswith("_") and not name.startswith("__") and target != module:
                bad.append(f"{where}: {name} is private to {target}")
            # a private module (or package) is its package's business: gearctrl._validate
            # serves all of gearctrl, gearctrl.plot._mesh only gearctrl.plot, the modules
            # of gearctrl.simulation._engine only gearctrl.simulation (and the layers
            # PRIVATE_OK names)
            parts = target.split(".")
            for i, part in enumerate(parts):
                if not part.startswith("_") or part.startswith("__"):
                    continue
                private = ".".join(parts[: i + 1])
                owner = ".".join(parts[:i])
                allowed = PRIVATE_OK.get(private)
                inside = module == owner or module.startswith(owner + ".")
                if not inside and (allowed is None or here not in allowed):
                    bad.append(f"{where}: {target} is a private module of another package")
                break
    return bad


def package_sources() -> dict[str, tuple[str, bool]]:
    out = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        out[_module_name(path, PACKAGE)] = (path.read_text(), path.name == "__init__.py")
    return out


CYCLE_OK: dict[tuple[str, str], str] = {
    ("gearctrl.gearbox", "gearctrl.simulation.ltv"): (
        "Gearbox.ltv() builds a simulation.GearboxLTV, and the simulation engine builds on "
        "the gearbox (gearbox -> simulation.ltv -> simulation engine -> gearbox); the "
        "import runs inside the method, when gearbox is long loaded, so the circle never "
        "runs at import time"
    ),
}
"""Module arrows that may close an import circle, (importer, imported) -> why."""



def import_graph(sources: dict[str, tuple[str, bool]]) -> dict[str, set[str]]:
    """``{module: modules it imports}`` inside gearctrl, function-level imports included.

    ``from pkg import name`` is an arrow to the submodule ``pkg.name`` when that is a
    module, else to ``pkg``. The implicit import of a module's parent packages is left
    out: ``gearctrl.mesh`` importing ``gearctrl.mesh.crack``, which Python starts by
    importing ``gearctrl.mesh``, is how every package loads, not a circle.
    """
    graph: dict[str, set[str]] = {m: set() for m in sources}
    for module, (source, is_package) in sources.items():
        for target, name, _ in imports_of(source, module, is_package=is_package):
            sub = f"{target}.{name}"
            there = sub if name and sub in sources else target
            if there != module:
                graph[module].add(there)
    return graph


def import_cycles(graph: dict[str, set[str]],
                  allowed: dict[tuple[str, str], str] | None = None) -> list[frozenset[str]]:
    """The import circles of ``graph``: its strongly connected components of more than
    one module (Tarjan), after dropping the ``allowed`` arrows."""
    allowed = CYCLE_OK if allowed is None else allowed
    edges = {m: sorted(t for t in ts if (m, t) not in allowed and t in graph)
             for m, ts in graph.items()}
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    out: list[frozenset[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in edges[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = set()
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.add(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(frozenset(comp))

    for v in sorted(edges):
        if v not in index:
            visit(v)
    return out


# -- the package -------------------------------------------------------------------------
def test_every_module_has_a_layer():
    rank = _rank()
    layers = {layer_of(m) for m in package_sources()}
    unknown = layers - set(rank) - {BESIDE, "__init__"}
    assert not unknown, f"modules without a layer in LAYERS: {sorted(unknown)}"


def test_imports_flow_one_way():
    bad = violations(package_sources())
    assert not bad, "imports against the flow:\n" + "\n".join(bad)


def test_every_allowed_exception_is_used_and_explained():
    used = set()
    for module, (source, is_package) in package_sources().items():
        for target, _, _ in imports_of(source, module, is_package=is_package):
            used.add((layer_of(module), layer_of(target)))
    for arrow, reason in ALLOWED.items():
        assert arrow in used, f"ALLOWED lists {arrow}, which no import uses any more"
        assert len(reason) > 20


def test_the_import_graph_has_no_cycle():
    cycles = import_cycles(import_graph(package_sources()))
    assert not cycles, "import circles:\n" + "\n".join(" <-> ".join(sorted(c)) for c in cycles)


def test_every_cycle_exception_is_used_and_explained():
    graph = import_graph(package_sources())
    for (importer, imported), reason in CYCLE_OK.items():
        assert imported in graph[importer], f"CYCLE_OK lists {importer} -> {imported}, unused"
        assert len(reason) > 20
        # it is a real circle: without the exception, the two modules form one
        assert any({importer, imported} <= c for c in import_cycles(graph, allowed={}))


def test_every_module_declares_all():
    missing = [m for m, (src, _) in package_sources().items()
               if m != "gearctrl.__main__" and "__all__" not in src]
    assert not missing, f"modules without __all__: {missing}"


# -- the checker itself -------------------------------------------------------------------
def test_checker_catches_a_back_arrow_at_module_level():
    sources = {"gearctrl.mesh.curve": ("from ..study import run_study\n", False)}
    assert violations(sources) == [
        "gearctrl.mesh.curve:1 imports gearctrl.study.run_study: mesh sits below study in "
        "the flow"
    ]


def test_checker_catches_a_lazy_back_arrow_and_a_compute_module_drawing():
    source = (
        "def f():\n"
        "    from ..study.run import run_study\n"
        "    from .. import plot\n"
    )
    bad = violations({"gearctrl.stability.sweep": (source, False)})
    assert len(bad) == 2
    assert "stability sits below study" in bad[0]
    assert "may import plot" in bad[1]


def test_checker_catches_private_names_and_modules():
    bad = violations({
        "gearctrl.study.run": ("from ..signals import _order_masks\n", False),
        "gearctrl.datasets": ("from .simulation._engine.cf4 import C1\n", False),
        "gearctrl.metrics": ("from .simulation._engine import _N_AUG\n", False),
        "gearctrl.report.paper": ("from ..plot._mesh import mesh_stiffness_plot\n", False),
    })
    assert any("_order_masks is private" in b for b in bad)
    assert any("_N_AUG is private" in b for b in bad)
    assert any("gearctrl.datasets" in b and "private module" in b for b in bad)
    assert any("private module of another package" in b for b in bad)


@pytest.mark.parametrize(
    ("module", "source"),
    [
        ("gearctrl.stability.floquet", "from ..simulation._engine.cf4 import C1\n"),
        ("gearctrl.gearbox", "def ltv(self):\n    from .simulation.ltv import GearboxLTV\n"),
        ("gearctrl.report.paper", "from .. import plot\n"),
        ("gearctrl.study.run", "from ..indicators import window_features\n"),
        ("gearctrl.mesh.energy",
         "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from ..gear import X\n"),
    ],
)
def test_checker_accepts_the_listed_exceptions_and_downward_arrows(module, source):
    assert violations({module: (source, False)}) == []


def test_cycle_checker_catches_a_lazy_circle_and_spares_the_allowed_arrow():
    sources = {
        "gearctrl.a": ("from .b import x\n", False),
        "gearctrl.b": ("def f():\n    from .c import y\n", False),
        "gearctrl.c": ("def g():\n    from . import a\n", False),
        "gearctrl.d": ("from .a import x\n", False),
    }
    graph = import_graph(sources)
    assert graph["gearctrl.c"] == {"gearctrl.a"}
    assert import_cycles(graph, allowed={}) == [
        frozenset({"gearctrl.a", "gearctrl.b", "gearctrl.c"})]
    assert import_cycles(graph, allowed={("gearctrl.c", "gearctrl.a"): "why"}) == []


def test_cycle_checker_ignores_a_package_loading_its_own_modules():
    sources = {
        "gearctrl.p": ("from .m import x\n", True),
        "gearctrl.p.m": ("from .n import y\n", False),
        "gearctrl.p.n": ("import numpy\n", False),
    }
    assert import_cycles(import_graph(sources)) == []


# -- the maps match the code ------------------------------------------------------------
def _documented_modules(path: Path) -> list[str]:
    rows = re.findall(r"^\| `(gearctrl[\w.]*)` \|", path.read_text(), flags=re.MULTILINE)
    return rows


def _expected_modules() -> set[str]:
    """Every module a newcomer may need to find: subpackage ``__init__`` files and the
    figures' private drawing modules are represented by their package."""
    out = set()
    for module, (_, is_package) in package_sources().items():
        if module in ("gearctrl", "gearctrl.__main__") or module.startswith("gearctrl.plot."):
            continue
        if is_package and module != "gearctrl.plot":
            continue
        out.add(module)
    return out


def test_module_tables_list_every_module_once():
    """One module table, in docs/architecture.md; the README points to it."""
    doc = "docs/architecture.md"
    rows = _documented_modules(PACKAGE.parent / doc)
    assert len(rows) == len(set(rows)), f"{doc} lists a module twice"
    assert set(rows) == _expected_modules(), (
        f"{doc} is out of date: missing {sorted(_expected_modules() - set(rows))}, "
        f"stale {sorted(set(rows) - _expected_modules())}"
    )


def test_the_readme_points_to_the_one_module_table():
    """The README names the top-level modules and packages only (checked below): no
    module inside a package, whose one table is docs/architecture.md's."""
    readme = (PACKAGE.parent / "README.md").read_text()
    inner = [m for m in _documented_modules(PACKAGE.parent / "README.md") if m.count(".") > 1]
    assert not inner, f"README copies the module table: {inner}"
    assert "docs/architecture.md" in readme


def test_the_readme_names_every_top_level_module_once():
    """The README's glance at the package: each public top-level module or package,
    once, and nothing else (the module-level table stays in docs/architecture.md)."""
    readme = (PACKAGE.parent / "README.md").read_text()
    names = re.findall(r"^\| `gearctrl\.([a-z]\w*)` \|", readme, flags=re.MULTILINE)
    top = {m.split(".")[1] for m in package_sources()
           if m.count(".") >= 1 and not m.split(".")[1].startswith("_")}
    assert len(names) == len(set(names)), "the README names a module twice"
    assert set(names) == top, (f"missing {sorted(top - set(names))}, "
                               f"stale {sorted(set(names) - top)}")


# -- public namespaces -----------------------------------------------------------------
def _public_modules() -> list[str]:
    """Every module a user can import: no private segment, no ``__main__``."""
    return sorted(m for m in package_sources()
                  if m != "gearctrl.__main__"
                  and not any(part.startswith("_") for part in m.split(".")[1:]))


@pytest.mark.parametrize("module", _public_modules())
def test_dir_of_a_public_module_lists_its_public_names_only(module):
    import importlib

    mod = importlib.import_module(module)
    listed = set(dir(mod))
    # tab completion: the names of __all__, not np, ct, Callable or the submodules used
    assert listed == set(mod.__all__), (
        f"dir({module}) has {sorted(listed - set(mod.__all__))} beyond __all__ and lacks "
        f"{sorted(set(mod.__all__) - listed)}")
    # and each of them is really there
    for name in mod.__all__:
        assert hasattr(mod, name), f"{module}.__all__ names {name!r}, which is missing"


def test_the_namespace_test_covers_the_package():
    modules = _public_modules()
    assert "gearctrl" in modules and "gearctrl.datasets.prognostics" in modules
    assert "gearctrl._validate" not in modules and "gearctrl.plot._mesh" not in modules
    assert "gearctrl.signals.envelope" in modules and "gearctrl.indicators.registry" in modules

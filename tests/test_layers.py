"""The layering (DESIGN §2–3): the import graph of ``glbench/`` has no cycle between
files; ``sim`` is physics only; ``bench`` never calls PyBullet (only ``sim`` does); the
control loop is written once (``trials/loop.py``); the command line loads neither
PyBullet nor torch until a command needs them.
"""

import ast
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1] / "glbench"


def _module_name(path: pathlib.Path, root: pathlib.Path) -> str:
    parts = path.relative_to(root.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _runtime_nodes(tree: ast.AST):
    """Every node, skipping ``if TYPE_CHECKING:`` blocks (imports for annotations only)."""
    stack = [tree]
    while stack:
        node = stack.pop()
        yield node
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.If) and "TYPE_CHECKING" in ast.unparse(child.test):
                stack.extend(child.orelse)
                continue
            stack.append(child)


def _imports(path: pathlib.Path, root: pathlib.Path, modules: set[str]) -> set[str]:
    """The glbench modules (files) that ``path`` imports at run time, lazy imports in
    functions included; ``from package import module`` names the module.
    """
    name = _module_name(path, root)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out: set[str] = set()
    for node in _runtime_nodes(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parts = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join([*parts, base] if base else parts)
            for a in node.names:
                out.add(f"{base}.{a.name}" if f"{base}.{a.name}" in modules else base)
    return {m for m in out if m in modules and m != name}


def _graph(root: pathlib.Path = ROOT) -> dict[str, set[str]]:
    files = sorted(root.rglob("*.py"))
    modules = {_module_name(f, root) for f in files}
    return {_module_name(f, root): _imports(f, root, modules) for f in files}


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components with more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                out.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def _raw_imports(path: pathlib.Path) -> set[str]:
    out: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom) and not node.level:
            out.add(node.module or "")
    return out


def test_the_import_graph_of_glbench_has_no_cycle():
    graph = _graph()
    assert len(graph) > 50  # the scan sees the package
    assert "glbench.sim.world" in graph["glbench.trials.pull"]
    assert _cycles(graph) == []


def test_the_cycle_check_catches_a_lazy_import_cycle(tmp_path):
    pkg = tmp_path / "glbench"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "a.py").write_text("from glbench.b import f\n")
    (pkg / "b.py").write_text("def f():\n    from glbench import a\n")
    (pkg / "c.py").write_text("from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from glbench.a import f\n")
    graph = _graph(pkg)
    assert _cycles(graph) == [["glbench.a", "glbench.b"]]
    assert graph["glbench.c"] == set()


def test_sim_is_physics_only():
    bad = [
        f"{f.relative_to(ROOT.parent)}: {m}"
        for f in sorted((ROOT / "sim").rglob("*.py"))
        for m in _raw_imports(f)
        if m.startswith(("glbench.sensing", "glbench.control", "glbench.trials", "glbench.bench"))
    ]
    assert bad == []


def test_only_sim_calls_pybullet():
    bad = [
        f"{f.relative_to(ROOT.parent)}: {m}"
        for f in sorted(ROOT.rglob("*.py"))
        if f.relative_to(ROOT).parts[0] != "sim"
        for m in _raw_imports(f)
        if m.split(".")[0] in ("pybullet", "pybullet_data")
    ]
    assert bad == []


def _loop_calls(path: pathlib.Path) -> list[str]:
    """Calls that tick a rig or step a controller: ``<…rig…>.tick(…)`` and
    ``<…controller…>.step(…)``.
    """
    out = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute):
            receiver = ast.unparse(node.func.value).lower()
            if (node.func.attr == "tick" and "rig" in receiver) or (
                node.func.attr == "step" and "controller" in receiver
            ):
                out.append(f"{path.name}:{node.lineno}: {ast.unparse(node.func)}")
    return out


def test_the_control_loop_is_written_once():
    # sim's own validation steps its rig under a fixed command; every protocol that
    # estimates or controls runs on trials/loop.py
    outside = [
        call
        for f in sorted(ROOT.rglob("*.py"))
        if f.relative_to(ROOT).parts[0] != "sim" and f != ROOT / "trials" / "loop.py"
        for call in _loop_calls(f)
    ]
    assert outside == []
    assert _loop_calls(ROOT / "trials" / "loop.py")


def test_the_loop_check_catches_a_second_loop(tmp_path):
    f = tmp_path / "glbench" / "x.py"
    f.parent.mkdir()
    f.write_text("def run(rig, controller, r, e):\n    rig.tick(controller.step(r, e))\n")
    assert len(_loop_calls(f)) == 2


def test_importing_the_command_line_and_the_registries_loads_neither_pybullet_nor_torch():
    modules = "glbench.cli, glbench.bench.kinds, glbench.bench.runner, glbench.bench.entries, glbench.grippers"
    code = f"import sys, {modules}; print(sorted(m for m in ('pybullet', 'torch') if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"

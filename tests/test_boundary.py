"""The sensor/ground-truth boundary (DESIGN §4): driver, sensing and control never
import pybullet or glbench.sim."""

import ast
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1] / "glbench"
GUARDED = ("driver", "sensing", "control")


def _imports(path: pathlib.Path) -> list[str]:
    out = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            out += [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            module = node.module or ""
            if node.level:  # relative: resolve against the package
                package = path.relative_to(ROOT.parent).parent.parts[
                    : len(path.relative_to(ROOT.parent).parts) - node.level
                ]
                module = ".".join((*package, module)) if module else ".".join(package)
            out.append(module)
    return out


def _forbidden(module: str) -> bool:
    return module.split(".", maxsplit=1)[0] in ("pybullet", "pybullet_data") or module.startswith("glbench.sim")


def test_guarded_packages_exist():
    # a guarded package without files would pass the checks below vacuously
    for package in GUARDED:
        assert len(list((ROOT / package).rglob("*.py"))) >= 2, package


def test_the_mechanism_model_needs_numpy_alone():
    """The model (Eqs. 1–35) is plain numpy: no simulator, no learning, nothing of
    glbench's but itself and its errors — what a gripper designer reuses alone."""
    import sys

    allowed = {"numpy", "glbench"}
    found = {}
    for f in sorted((ROOT / "mechanism").rglob("*.py")):
        for m in _imports(f):
            top = m.split(".", maxsplit=1)[0]
            inside = m.startswith(("glbench.mechanism", "glbench.errors")) or top != "glbench"
            if not m or top == "__future__" or top in sys.stdlib_module_names:
                continue
            if top not in allowed or not inside:
                found[f"{f.relative_to(ROOT.parent)}: {m}"] = True
    assert list(found) == []


@pytest.mark.parametrize("package", GUARDED)
def test_no_ground_truth_imports(package):
    bad = [
        f"{f.relative_to(ROOT.parent)}: {m}"
        for f in sorted((ROOT / package).rglob("*.py"))
        for m in _imports(f)
        if _forbidden(m)
    ]
    assert bad == []


def test_the_check_catches_a_breach(tmp_path):
    leak = tmp_path / "leak.py"
    leak.write_text("import pybullet as pb\nfrom glbench.sim.truth import sample_truth\n")
    assert [m for m in _imports(leak) if _forbidden(m)] == ["pybullet", "glbench.sim.truth"]

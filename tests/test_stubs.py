"""The typed stubs python/armduet/_core.pyi against the compiled module:
the same public names both ways (module level and per class), the same
__all__, and mypy's stubtest on every signature."""

from __future__ import annotations

import ast
import os
import subprocess
import sys
from pathlib import Path

import pytest

import armduet
from armduet import _core

STUB = Path(armduet.__file__).with_name("_core.pyi")


def _stub_tree() -> ast.Module:
    return ast.parse(STUB.read_text())


def _stub_names(body: list[ast.stmt]) -> set[str]:
    names: set[str] = set()
    for node in body:
        if isinstance(node, (ast.ClassDef, ast.FunctionDef)):
            names.add(node.name)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names.add(node.target.id)
        elif isinstance(node, ast.Assign):
            names.update(t.id for t in node.targets if isinstance(t, ast.Name))
    return names


def _public(names: set[str]) -> set[str]:
    return {n for n in names if not n.startswith("_")}


def test_module_names_match_both_ways() -> None:
    stub = _public(_stub_names(_stub_tree().body)) | ({"__version__"} & _stub_names(_stub_tree().body))
    runtime = _public(set(dir(_core))) | {"__version__"}
    assert runtime - stub == set(), f"in the extension but not in {STUB.name}"
    assert stub - runtime == set(), f"in {STUB.name} but not in the extension"


def test_stub_all_is_the_runtime_all() -> None:
    tree = _stub_tree()
    stub_all = next(
        ast.literal_eval(n.value)
        for n in tree.body
        if isinstance(n, ast.Assign) and any(getattr(t, "id", "") == "__all__" for t in n.targets)
    )
    assert sorted(stub_all) == sorted(_core.__all__)


def test_class_members_match_both_ways() -> None:
    classes = {n.name: n for n in _stub_tree().body if isinstance(n, ast.ClassDef)}
    runtime_classes = {n for n in dir(_core) if isinstance(getattr(_core, n), type)}
    assert set(classes) == runtime_classes
    for name, node in classes.items():
        cls = getattr(_core, name)
        # Members the extension defines on the class itself (not inherited from object/Exception).
        runtime = _public(set(vars(cls)))
        stub = _public(_stub_names(node.body))
        assert runtime - stub == set(), f"{name}: in the extension but not in the stub"
        assert stub - runtime == set(), f"{name}: in the stub but not in the extension"
        if "__len__" in vars(cls):
            assert "__len__" in _stub_names(node.body), name


def test_stubtest_checks_every_signature(tmp_path: Path) -> None:
    try:
        import mypy  # noqa: F401
    except ImportError:
        if os.environ.get("CI", "").lower() == "true":
            pytest.fail("CI=true but mypy (stubtest) is not installed; pip install '.[test]'")
        pytest.skip("mypy is not installed")
    pkg_root = Path(armduet.__file__).parent.parent
    cfg = Path(__file__).with_name("stubtest.ini")
    env = dict(os.environ)
    cwd = tmp_path
    if pkg_root.name != "site-packages":
        # A source tree (PYTHONPATH=python): mypy searches the working folder first.
        env["PYTHONPATH"] = str(pkg_root) + os.pathsep + os.environ.get("PYTHONPATH", "")
        cwd = pkg_root
    # Installed: run from an empty folder, since mypy takes every module in its
    # working folder for user code (site-packages' typing_extensions.py would
    # shadow the library's).
    out = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "armduet._core", "--mypy-config-file", str(cfg)],
        capture_output=True,
        text=True,
        cwd=cwd,
        env=env,
        timeout=300,
    )
    assert out.returncode == 0, out.stdout + out.stderr

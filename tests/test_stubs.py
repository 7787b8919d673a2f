"""The typed stubs of the compiled module, the stub package
python/armduet/_core/ (__init__.pyi re-exporting one stub per part of the
bindings), against the compiled module: the same public names both ways
(module level and per class), the same __all__, every topic stub's names
re-exported and none defined twice, each stub at most 400 lines, the
compiled module (not the stub folder) imported at run time, and mypy's
stubtest on every signature."""

from __future__ import annotations

import ast
import os
import subprocess
import sys
from pathlib import Path

import pytest

import armduet
from armduet import _core

STUBS = Path(armduet.__file__).with_name("_core")
INIT = STUBS / "__init__.pyi"


def _topic_stubs() -> list[Path]:
    return sorted(p for p in STUBS.glob("_*.pyi") if p.name != "__init__.pyi")


def _init_tree() -> ast.Module:
    return ast.parse(INIT.read_text())


def _stub_tree() -> ast.Module:
    """Every topic stub's definitions in one module body (what __init__.pyi re-exports)."""
    body: list[ast.stmt] = []
    for p in _topic_stubs():
        body += ast.parse(p.read_text()).body
    return ast.Module(body=body + _init_tree().body, type_ignores=[])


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


def _defined(body: list[ast.stmt]) -> list[str]:
    return [n.name for n in body if isinstance(n, (ast.ClassDef, ast.FunctionDef))]


def _public(names: set[str]) -> set[str]:
    return {n for n in names if not n.startswith("_")}


def test_module_names_match_both_ways() -> None:
    stub = _public(_stub_names(_stub_tree().body)) | ({"__version__"} & _stub_names(_stub_tree().body))
    runtime = _public(set(dir(_core))) | {"__version__"}
    assert runtime - stub == set(), f"in the extension but not in {STUBS.name}/"
    assert stub - runtime == set(), f"in {STUBS.name}/ but not in the extension"


def test_the_stub_package_re_exports_each_topic_stub_once() -> None:
    defined = [n for p in _topic_stubs() for n in _defined(ast.parse(p.read_text()).body)]
    assert len(defined) == len(set(defined)), "a name is defined in two topic stubs"
    reexported = {
        a.asname or a.name
        for n in _init_tree().body
        if isinstance(n, ast.ImportFrom) and (n.module or "").startswith("armduet._core._")
        for a in n.names
    }
    public = {n for n in defined if not n.startswith("_")}
    assert public == reexported, "every topic stub's public name is imported by __init__.pyi"
    assert _defined(_init_tree().body) == [], "__init__.pyi only re-exports"
    # The project's structure rule: no source file over about 400 lines (one job per file).
    for p in [INIT, *_topic_stubs()]:
        assert len(p.read_text().splitlines()) <= 400, p.name


def test_the_compiled_module_is_imported_not_the_stub_folder() -> None:
    # The stub folder has no __init__.py: the import system takes the extension
    # module file beside it over a namespace portion.
    assert _core.__spec__ is not None and _core.__spec__.origin is not None
    assert Path(_core.__spec__.origin).suffix in (".so", ".pyd"), _core.__spec__.origin
    assert not list(STUBS.glob("*.py")), "a .py file in the stub folder would shadow the extension"


def test_stub_all_is_the_runtime_all() -> None:
    tree = _init_tree()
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
    # The topic stubs (_robot.pyi, ...) have no module of their own at run time,
    # and stubtest checks a re-exported name only in the module that defines it:
    # each is checked against a module holding the compiled module's objects of
    # that topic (so every signature is checked once, where it is written).
    topics = {p.stem: _defined(ast.parse(p.read_text()).body) for p in _topic_stubs()}
    runner = (
        "import sys, types\n"
        "from armduet import _core\n"
        f"for topic, names in {topics!r}.items():\n"
        "    m = types.ModuleType('armduet._core.' + topic)\n"
        "    for n in names:\n"
        "        setattr(m, n, getattr(_core, n))\n"
        "    sys.modules[m.__name__] = m\n"
        "from mypy.stubtest import main\n"
        "sys.exit(main())\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", runner, "armduet._core", "--mypy-config-file", str(cfg)],
        capture_output=True,
        text=True,
        cwd=cwd,
        env=env,
        timeout=300,
    )
    assert out.returncode == 0, out.stdout + out.stderr

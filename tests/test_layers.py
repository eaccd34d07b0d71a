"""scripts/layers.py: the picture of the layers in docs/ is the one the code gives."""

from __future__ import annotations

import importlib.util
import shutil
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _load_layers():
    path = ROOT / "scripts" / "layers.py"
    spec = importlib.util.spec_from_file_location("foonlogic_layers", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


layers = _load_layers()


def test_committed_picture_is_what_the_code_gives():
    committed = (ROOT / "docs" / "layers.dot").read_text(encoding="utf-8")
    assert committed == layers.layers_dot(ROOT), (
        "docs/layers.dot is out of date: run `make layers` (python scripts/layers.py) and "
        "commit docs/layers.dot and docs/img/layers.svg"
    )


def test_the_real_boundary_is_drawn():
    """Python reaches Prolog through the engine's py_api:solve goals and the endpoints."""
    dot = layers.layers_dot(ROOT)
    assert 'Python_engine -> Prolog_api__py_api [color="#c0392b", penwidth=2, label="solve' in dot
    assert "Python_kb -> Prolog_api__py_api" in dot  # KnowledgeBase.call("stats", ...)
    assert "Python_cli -> Python_kb;" in dot
    assert layers.unknown_calls(ROOT) == []


def test_no_module_uses_a_layer_above_its_own():
    """kb/'s layers are stacked: api over execution over generalize over retrieval ... over core."""
    assert layers.upward_edges(ROOT) == []


def _write(root: Path, rel: str, text: str) -> None:
    p = root / rel
    p.parent.mkdir(parents=True, exist_ok=True)
    p.write_text(textwrap.dedent(text), encoding="utf-8")


@pytest.fixture
def tree(tmp_path: Path) -> Path:
    """A small checkout with kb/ in layer folders and a foonlogic package."""
    _write(
        tmp_path,
        "kb/foon.pl",
        """\
        :- module(foon, []).
        :- reexport(core/store).
        :- reexport('core/schema').
        :- use_module(api/py_api, []).
        :- use_module(library(lists)).
        """,
    )
    _write(tmp_path, "kb/core/store.pl", ":- module(foon_store, [with_store/2]).\n")
    _write(
        tmp_path,
        "kb/core/schema.pl",
        """\
        :- module(foon_schema, [unit/2]).
        :- use_module(store, [with_store/2]).
        """,
    )
    _write(
        tmp_path,
        "kb/api/py_api.pl",
        """\
        :- module(py_api, [solve/4]).
        :- use_module('../core/schema').
        endpoint(stats, _, 1).
        endpoint(stats, _, 2).
        """,
    )
    _write(
        tmp_path,
        "kb/retrieval/api.pl",
        """\
        :- module(foon_retrieval, []).
        :- use_module(core/schema,
                      [unit/2]).
        py_api:endpoint(task_tree, _, []).
        """,
    )
    _write(tmp_path, "kb/data/codes.pl", ":- use_module(core/store).\n")
    _write(tmp_path, "foonlogic/__init__.py", "from .kb import KnowledgeBase\n")
    _write(
        tmp_path,
        "foonlogic/kb.py",
        """\
        from .engine import solve


        class KnowledgeBase:
            def stats(self):
                return self.call("stats")
        """,
    )
    _write(tmp_path, "foonlogic/engine/__init__.py", 'GOAL = "py_api:solve(S, N, A, R)"\n')
    _write(tmp_path, "foonlogic/cli/__init__.py", "")
    _write(
        tmp_path,
        "foonlogic/cli/main.py",
        """\
        from .. import kb as _kb
        from ..kb import KnowledgeBase


        def run(kb: KnowledgeBase):
            from foonlogic.engine import solve
            kb.call_all("task_tree", limit=3)
            return kb.call("no_such_endpoint")
        """,
    )
    return tmp_path


def test_prolog_modules_layers_and_imports(tree):
    modules, edges, endpoints = layers.prolog_graph(tree)
    assert modules == {
        "foon": "entry",
        "core/store": "core",
        "core/schema": "core",
        "api/py_api": "api",
        "retrieval/api": "retrieval",
    }  # kb/data/ left out
    assert edges == {
        ("foon", "core/store", "reexport"),
        ("foon", "core/schema", "reexport"),
        ("foon", "api/py_api", "use_module"),
        ("core/schema", "core/store", "use_module"),
        ("api/py_api", "core/schema", "use_module"),
        ("retrieval/api", "core/schema", "use_module"),
    }
    assert endpoints == {"api/py_api": {"stats"}, "retrieval/api": {"task_tree"}}


def test_python_boxes_imports_and_calls(tree):
    boxes, imports, calls, solve = layers.python_graph(tree)
    assert boxes == {"__init__": "kb", "kb": "kb", "engine": "engine", "cli": "front"}
    assert imports == {("__init__", "kb"), ("kb", "engine"), ("cli", "kb"), ("cli", "engine")}
    assert calls == {"kb": {"stats"}, "cli": {"task_tree", "no_such_endpoint"}}
    assert solve == {"engine": {"solve"}}
    assert layers.unknown_calls(tree) == [("cli", "no_such_endpoint")]


def test_check_and_write(tree, capsys):
    assert layers.main(["--root", str(tree), "--check"]) == 1  # no docs/layers.dot yet
    rc = layers.main(["--root", str(tree)])
    err = capsys.readouterr().err
    assert "cli calls 'no_such_endpoint', which no endpoint answers" in err
    dot = (tree / "docs" / "layers.dot").read_text(encoding="utf-8")
    assert "Python_cli -> Prolog_retrieval__api" in dot
    assert layers._id("Prolog", "retrieval/api") != layers._id("Prolog", "retrieval_api")
    assert 'Prolog_foon [label="foon.pl\\n(re-exports 2 modules)"' in dot
    if shutil.which("dot"):
        assert rc == 0
        assert (tree / "docs" / "img" / "layers.svg").read_text().lstrip().startswith("<?xml")
    assert layers.main(["--root", str(tree), "--check"]) == 0

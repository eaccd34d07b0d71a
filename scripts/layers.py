#!/usr/bin/env python3
"""Draw the layers of foonlogic: which module calls which, and where Python meets Prolog.

    python scripts/layers.py            (or: make layers)
    python scripts/layers.py --check    exit 1 if docs/layers.dot is not what the code gives

Reads the code, nothing else:

- Prolog: the ``use_module``/``reexport`` directives of ``kb/**/*.pl``
  (data files in ``kb/data/`` and the examples aside), and which ``*_api.pl``
  files add ``py_api:endpoint/3`` clauses;
- Python: the imports of ``foonlogic/**/*.py`` (a subpackage is one box),
  the endpoints each module calls (``kb.call("name", ...)``,
  ``kb.call_all("name", ...)``), and the ``py_api:solve...`` goals of the
  engine.

It writes ``docs/layers.dot`` and, with Graphviz's ``dot``, ``docs/img/layers.svg``
(embedded in ``docs/design.md``).  ``tests/test_layers.py`` checks that the
committed DOT file is what the code gives, so the picture cannot drift: after
a change of imports or endpoints, run this script and commit both files.
"""

from __future__ import annotations

import argparse
import ast
import re
import shutil
import subprocess
import sys
from collections import defaultdict
from pathlib import Path

__all__ = ["layers_dot", "prolog_graph", "python_graph", "upward_edges", "unknown_calls", "main"]

ROOT = Path(__file__).resolve().parents[1]
DOT_FILE = Path("docs/layers.dot")
SVG_FILE = Path("docs/img/layers.svg")

# Layers of kb/, top to bottom: a module in a subfolder (kb/core/store.pl) is in
# that folder's layer (named here, in this order); a module at the top of kb/ is
# placed by the names listed (only the entry files are there).  A module uses
# only modules of its own layer or of layers below it (upward_edges/1 checks).
PL_LAYERS = {
    "entry": ("Prolog: the file to load, the swipl session", ["foon", "session"]),
    "api": ("Prolog: api/, the endpoints Python calls", []),
    "execution": ("Prolog: execution/, semantics and teams", []),
    "generalize": ("Prolog: generalize/, categories, similarity, substitution", []),
    "retrieval": ("Prolog: retrieval/, task trees", []),
    "analysis": ("Prolog: analysis/, networks and the motion taxonomy", []),
    "core": ("Prolog: core/, reader, store, merge, profiles", []),
}
PL_SKIP = ("data", "examples")

# Groups of foonlogic/: a subpackage is one box, named by its folder.
PY_LAYERS = {
    "front": ("Python: command line and explorer", ["cli", "explore", "__main__"]),
    "execution": (
        "Python: execution, recordings, serving",
        [
            "execution",
            "recordings",
            "recording_rows",
            "log_files",
            "viz",
            "serving",
            "schedule",
            "schedule_search",
            "dependencies",
            "learn",
        ],
    ),
    "wrappers": (
        "Python: wrappers of the KB's features",
        [
            "retrieval",
            "tree_query",
            "kitchen",
            "semantics",
            "team",
            "planning",
            "pddl",
            "weights",
            "generalize",
            "substitution",
            "expand",
            "experiment",
            "analysis",
            "taxonomy",
            "similarity",
        ],
    ),
    "kb": (
        "Python: knowledge base, data model, files",
        [
            "__init__",
            "kb",
            "load_report",
            "model",
            "errors",
            "objects_io",
            "objects_text",
            "inputs",
            "output",
        ],
    ),
    "engine": ("Python: the bridge (janus or pyswip)", ["engine"]),
}
OTHER = ("other", "not yet placed in a layer (scripts/layers.py)")

_DIRECTIVE = re.compile(
    r"^:-\s*(use_module|reexport|ensure_loaded)\(\s*([^,()\]]+(?:\([^()]*\))?)", re.MULTILINE
)
_ENDPOINT = re.compile(r"^(?:py_api:)?endpoint\(\s*([a-z][A-Za-z0-9_]*)\s*,", re.MULTILINE)
_SOLVE = re.compile(r"py_api:(solve\w*)")


def _layer_of(name: str, table: dict) -> str:
    for layer, (_, members) in table.items():
        if name in members:
            return layer
    return OTHER[0]


def prolog_graph(root: Path) -> tuple[dict[str, str], set[tuple[str, str, str]], dict[str, set]]:
    """The Prolog modules of ``root/kb``: {name: layer}, edges (from, to, kind), endpoints.

    A module's name is its path under ``kb/`` without ``.pl`` (``store``,
    ``core/store``); an edge's kind is ``use_module`` or ``reexport``;
    endpoints maps each module to the names of the ``py_api:endpoint/3``
    clauses it holds.
    """
    kb = root / "kb"
    files = sorted(p for p in kb.rglob("*.pl") if p.relative_to(kb).parts[0] not in PL_SKIP)
    names = {p: p.relative_to(kb).with_suffix("").as_posix() for p in files}
    by_path = {p.resolve(): n for p, n in names.items()}
    modules: dict[str, str] = {}
    edges: set[tuple[str, str, str]] = set()
    endpoints: dict[str, set] = {}
    for path, name in names.items():
        parts = name.split("/")
        modules[name] = parts[0] if len(parts) > 1 else _layer_of(name, PL_LAYERS)
        text = path.read_text(encoding="utf-8")
        for kind, spec in _DIRECTIVE.findall(text):
            target = _resolve_pl(spec.strip(), path, kb, by_path)
            if target is not None and target != name:
                edges.add((name, target, "reexport" if kind == "reexport" else "use_module"))
        found = set(_ENDPOINT.findall(text))
        if found:
            endpoints[name] = found
    return modules, edges, endpoints


def _resolve_pl(spec: str, path: Path, kb: Path, by_path: dict[Path, str]) -> str | None:
    """The module a ``use_module`` argument names, if it is one of kb/'s."""
    m = re.fullmatch(r"([a-z_]\w*)\((.*)\)", spec)
    if m:
        if m.group(1) == "library":
            return None
        bases, spec = [kb], m.group(2)  # an alias of our own: search from kb/
    else:
        bases = [path.parent, kb]
    rel = spec.strip().strip("'\"").replace(" ", "")
    for base in bases:
        p = (base / rel).with_suffix(".pl").resolve()
        if p in by_path:
            return by_path[p]
    return None


def _py_node(dotted: str) -> str | None:
    """The box a module ``foonlogic.x.y`` is drawn in: ``x`` (a subpackage or a module)."""
    parts = dotted.split(".")
    if parts[0] != "foonlogic":
        return None
    if len(parts) == 1:
        return "__init__"
    return parts[1]


def python_graph(
    root: Path,
) -> tuple[dict[str, str], set[tuple[str, str]], dict[str, set], dict[str, set]]:
    """The Python boxes of ``root/foonlogic``: {box: layer}, import edges, calls, solve goals.

    calls maps a box to the endpoint names its code passes to
    ``call``/``call_all``; solve maps a box to the ``py_api:solve...`` goals
    its code names.
    """
    pkg = root / "foonlogic"
    files = sorted(pkg.rglob("*.py"))
    known = {_dotted(root, p) for p in files}
    boxes: dict[str, str] = {}
    imports: set[tuple[str, str]] = set()
    calls: dict[str, set] = defaultdict(set)
    solve: dict[str, set] = defaultdict(set)
    for path in files:
        dotted = _dotted(root, path)
        box = _py_node(dotted)
        assert box is not None
        boxes[box] = _layer_of(box, PY_LAYERS)
        source = path.read_text(encoding="utf-8")
        solve[box].update(_SOLVE.findall(source))
        tree = ast.parse(source, filename=str(path))
        is_pkg = path.name == "__init__.py"
        for node in ast.walk(tree):
            for target in _imported(node, dotted, is_pkg, known):
                other = _py_node(target)
                if other is not None and other != box:
                    imports.add((box, other))
            if (
                isinstance(node, ast.Call)
                and isinstance(node.func, ast.Attribute)
                and node.func.attr in ("call", "call_all")
            ):
                for arg in node.args[:2]:
                    if isinstance(arg, ast.Constant) and isinstance(arg.value, str):
                        calls[box].add(arg.value)
    return (
        boxes,
        imports,
        {k: v for k, v in calls.items() if v},
        {k: v for k, v in solve.items() if v},
    )


def _dotted(root: Path, path: Path) -> str:
    rel = path.relative_to(root).with_suffix("")
    parts = rel.parts[:-1] if rel.name == "__init__" else rel.parts
    return ".".join(parts)


def _imported(node: ast.AST, dotted: str, is_pkg: bool, known: set[str]) -> list[str]:
    """The foonlogic modules an import statement brings in."""
    if isinstance(node, ast.Import):
        return [a.name for a in node.names]
    if not isinstance(node, ast.ImportFrom):
        return []
    if node.level:
        base = dotted.split(".") if is_pkg else dotted.split(".")[:-1]
        base = base[: len(base) - (node.level - 1)]
        module = ".".join(base + ([node.module] if node.module else []))
    else:
        module = node.module or ""
    subs = [f"{module}.{a.name}" for a in node.names if f"{module}.{a.name}" in known]
    return subs or [module]


def _id(kind: str, name: str) -> str:
    """A DOT node id; a folder's ``/`` is ``__``, so that ``retrieval/api`` and
    ``retrieval_api`` stay two nodes."""
    return f"{kind}_" + re.sub(r"\W", "_", name.replace("/", "__"))


def layers_dot(root: Path = ROOT) -> str:
    """The DOT text of the picture of ``root``'s layers (deterministic: sorted throughout)."""
    modules, pl_edges, endpoints = prolog_graph(root)
    boxes, imports, calls, solve = python_graph(root)
    owner: dict[str, list[str]] = defaultdict(list)
    for module, names in endpoints.items():
        for n in names:
            owner[n].append(module)
    out = [
        "// Written by scripts/layers.py from the code: do not edit, run `make layers`.",
        "digraph foonlogic_layers {",
        '  graph [rankdir=TB, fontname="DejaVu Sans", fontsize=11, newrank=true, '
        "nodesep=0.15, ranksep=0.5];",
        '  node [shape=box, style="rounded,filled", fontname="DejaVu Sans", fontsize=10, '
        "height=0.3];",
        '  edge [color="#777777", arrowsize=0.6];',
    ]

    def cluster(side: str, table: dict, members: dict[str, str], colour: str, label) -> None:
        layers = list(table) + ([OTHER[0]] if OTHER[0] in members.values() else [])
        layers += sorted({v for v in members.values() if v not in layers})
        out.append(
            f'  subgraph cluster_{side} {{ label="{side}"; fontsize=13; '
            'style="rounded"; color="#bbbbbb";'
        )
        for layer in layers:
            names = sorted(n for n, v in members.items() if v == layer)
            if not names:
                continue
            title = (
                table[layer][0]
                if layer in table
                else (OTHER[1] if layer == OTHER[0] else f"{side}: {layer}/")
            )
            out.append(
                f"    subgraph {_id('cluster_' + side, layer)} {{ "
                f'label="{title}"; style="rounded,filled"; fillcolor="{colour}"; '
                'color="#999999";'
            )
            for n in names:
                out.append(f'      {_id(side, n)} [label="{label(n)}", fillcolor="white"];')
            out.append("    }")
        out.append("  }")

    cluster(
        "Python",
        PY_LAYERS,
        boxes,
        "#e8f0fb",
        lambda n: n + ".py" if n in _modules_not_packages(root) else n + "/",
    )
    reexports: dict[str, int] = defaultdict(int)
    for a, _, kind in pl_edges:
        if kind == "reexport":
            reexports[a] += 1
    cluster(
        "Prolog",
        PL_LAYERS,
        modules,
        "#fbf0e6",
        lambda n: n + ".pl" + (f"\\n(re-exports {reexports[n]} modules)" if n in reexports else ""),
    )
    for a, b in sorted(imports):
        out.append(f"  {_id('Python', a)} -> {_id('Python', b)};")
    for a, b, kind in sorted(pl_edges):
        if kind != "reexport":  # those are counted in the label
            out.append(f"  {_id('Prolog', a)} -> {_id('Prolog', b)};")
    py_api = next((n for n in sorted(modules) if n.rsplit("/", 1)[-1] == "py_api"), None)
    for module, names in sorted(endpoints.items()):
        if py_api is not None and module != py_api:
            out.append(
                f"  {_id('Prolog', module)} -> {_id('Prolog', py_api)} "
                f'[style=dotted, label="{len(names)} endpoints"];'
            )
    for box, goals in sorted(solve.items()):
        if py_api is not None:
            out.append(
                f"  {_id('Python', box)} -> {_id('Prolog', py_api)} "
                f'[color="#c0392b", penwidth=2, label="{", ".join(sorted(goals))}"];'
            )
    for box, names in sorted(calls.items()):
        per: dict[str, int] = defaultdict(int)
        for n in names:
            for module in owner.get(n, []):
                per[module] += 1
        for module, k in sorted(per.items()):
            out.append(
                f"  {_id('Python', box)} -> {_id('Prolog', module)} "
                f'[color="#c0392b", style=dashed, label="{k}"];'
            )
    out.append("}")
    return "\n".join(out) + "\n"


def _modules_not_packages(root: Path) -> set[str]:
    return {p.stem for p in (root / "foonlogic").glob("*.py")}


def upward_edges(root: Path = ROOT) -> list[tuple[str, str]]:
    """(from, to) for each ``use_module`` of a Prolog module in a layer above its own.

    Layers are ranked by their order in ``PL_LAYERS``; a module not placed
    in one is not checked.
    """
    modules, edges, _ = prolog_graph(root)
    rank = {layer: i for i, layer in enumerate(PL_LAYERS)}
    return sorted(
        (a, b)
        for a, b, _ in edges
        if modules[a] in rank and modules[b] in rank and rank[modules[b]] < rank[modules[a]]
    )


def unknown_calls(root: Path = ROOT) -> list[tuple[str, str]]:
    """(box, name) for each ``call("name")`` that no ``py_api:endpoint/3`` clause answers."""
    _, _, endpoints = prolog_graph(root)
    defined = set().union(*endpoints.values()) if endpoints else set()
    _, _, calls, _ = python_graph(root)
    return sorted((b, n) for b, ns in calls.items() for n in ns if n not in defined)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--root", type=Path, default=ROOT, help="the checkout (default: this one)")
    ap.add_argument(
        "--check",
        action="store_true",
        help="write nothing; exit 1 if docs/layers.dot is not what the code gives",
    )
    args = ap.parse_args(argv)
    text = layers_dot(args.root)
    dot_path = args.root / DOT_FILE
    if args.check:
        same = dot_path.is_file() and dot_path.read_text(encoding="utf-8") == text
        print(f"{DOT_FILE}: " + ("up to date" if same else "out of date: run make layers"))
        return 0 if same else 1
    for box, name in unknown_calls(args.root):
        print(f"layers: warning: {box} calls {name!r}, which no endpoint answers", file=sys.stderr)
    for a, b in upward_edges(args.root):
        print(f"layers: warning: {a} uses {b}, a module of a layer above its own", file=sys.stderr)
    dot_path.parent.mkdir(parents=True, exist_ok=True)
    dot_path.write_text(text, encoding="utf-8")
    print(f"wrote {DOT_FILE}")
    dot = shutil.which("dot")
    if dot is None:
        print("layers: no Graphviz `dot` on PATH: docs/img/layers.svg not redrawn", file=sys.stderr)
        return 1
    svg = subprocess.run([dot, "-Tsvg"], input=text.encode(), capture_output=True, check=True)
    (args.root / SVG_FILE).parent.mkdir(parents=True, exist_ok=True)
    (args.root / SVG_FILE).write_bytes(svg.stdout)
    print(f"wrote {SVG_FILE}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

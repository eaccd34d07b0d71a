"""A task tree as a bipartite graph: JSON for the explorer, DOT, SVG and PNG through graphviz.

The graph is drawn as FOON's figures draw it: object nodes (lime-green
ellipses, the goal outlined) and motion nodes (one per step, a box
coloured by its performer: blue for the robot, orange for the human, as
in the run recordings of :mod:`foonlogic.viz.rerun`), edges input ->
motion -> output.  Object nodes are identified by their text at the
tree's hierarchy level, so an object made by one step and used by a later
one is one node.

DOT text needs nothing installed; SVG and PNG are drawn by graphviz's
``dot`` program (Debian's ``graphviz`` package, installed by
``scripts/setup.sh``) through the ``graphviz`` Python package.

Examples
--------
>>> from foonlogic.model import Node, State, Step, TaskTree
>>> tea, sweet = Node("tea", (State("plain"),)), Node("tea", (State("sweet"),))
>>> tree = TaskTree(sweet, (Step(7, "stir", (tea, Node("spoon")), (sweet,), 0.9),),
...                 success_probability=0.9)
>>> g = tree_graph(tree)
>>> [(n["id"], n["kind"]) for n in g["nodes"]]
[('m1', 'motion'), ('o1', 'object'), ('o2', 'object'), ('o3', 'object')]
>>> g["edges"]
[{'source': 'o1', 'target': 'm1'}, {'source': 'o2', 'target': 'm1'},
 {'source': 'm1', 'target': 'o3'}]
>>> print(tree_dot(tree).splitlines()[0])
digraph "task tree" {
"""

from __future__ import annotations

import os
import sys
import tempfile
from pathlib import Path

from ..model import Node, TaskTree

__all__ = [
    "tree_graph",
    "tree_dot",
    "render",
    "render_tree",
    "write_atomically",
    "FORMATS",
    "PERFORMER_COLOURS",
    "OBJECT_COLOUR",
    "GraphvizMissing",
    "graphviz_available",
]

FORMATS = ("dot", "svg", "png")
"""The file formats :func:`render_tree` writes."""

PERFORMER_COLOURS = {"robot": "#4c72b0", "human": "#dd8452"}
"""Fill colours of motion nodes by performer (the recordings' colours)."""

OBJECT_COLOUR = "#9be15d"
"""Fill colour of object nodes (FOON-view draws them lime-green)."""


class GraphvizMissing(RuntimeError):
    """SVG or PNG was asked for and graphviz's ``dot`` program is not installed."""


def _percent(p: float) -> str:
    return f"{100 * p:.4g}%"


def tree_graph(tree: TaskTree) -> dict:
    """The task tree as ``{"nodes": [...], "edges": [...]}`` (the explorer's JSON).

    Motion nodes come first (``id`` ``m1``, ``m2``... in step order), then
    object nodes (``o1``... in order of first appearance).  A motion node
    has ``kind`` ``"motion"``, ``step``, ``unit``, ``motion``, ``performer``
    and ``success_rate``; an object node ``kind`` ``"object"``, ``object``
    (the canonical JSON), ``text``, ``goal`` (is it the tree's goal) and
    ``leaf`` (no step of the tree makes it: it comes from the kitchen).
    """
    level = tree.level
    motions: list[dict] = []
    objects: dict[Node, str] = {}
    edges: list[dict] = []
    made: set[Node] = set()

    def obj(node: Node) -> str:
        key = node.at_level(level)
        if key not in objects:
            objects[key] = f"o{len(objects) + 1}"
        return objects[key]

    for i, step in enumerate(tree.steps, start=1):
        mid = f"m{i}"
        motions.append(
            {
                "id": mid,
                "kind": "motion",
                "step": i,
                "unit": step.unit,
                "motion": step.motion,
                "performer": step.performer,
                "success_rate": step.success_rate,
                "text": f"{i}. {step.motion} ({step.performer} {_percent(step.success_rate)})",
            }
        )
        for n in step.inputs:
            edges.append({"source": obj(n), "target": mid})
        for n in step.outputs:
            edges.append({"source": mid, "target": obj(n)})
            made.add(n.at_level(level))
    if not tree.steps:
        obj(tree.goal)
    goal = tree.goal.at_level(level)
    nodes = list(motions)
    for node, oid in objects.items():
        nodes.append(
            {
                "id": oid,
                "kind": "object",
                "object": node.to_json(),
                "text": str(node),
                "goal": node == goal,
                "leaf": node not in made,
            }
        )
    return {"nodes": nodes, "edges": edges}


def _dot_string(text: str) -> str:
    """``text`` as a DOT double-quoted string (backslashes, quotes and line ends escaped)."""
    out = text.replace("\\", "\\\\").replace('"', '\\"')
    return '"' + out.replace("\r", " ").replace("\n", "\\n") + '"'


def tree_dot(tree: TaskTree) -> str:
    """The task tree in graphviz's DOT language, laid out top to bottom."""
    g = tree_graph(tree)
    title = (
        f"{tree.goal}: {len(tree.steps)} step(s), success probability "
        f"{_percent(tree.success_probability)}"
        + (f", {tree.human_steps} by the human" if tree.human_steps else "")
    )
    lines = [
        'digraph "task tree" {',
        f'  graph [rankdir=TB, labelloc=t, fontname="DejaVu Sans", label={_dot_string(title)}];',
        '  node [fontname="DejaVu Sans", fontsize=10];',
        "  edge [arrowsize=0.7];",
    ]
    for n in g["nodes"]:
        if n["kind"] == "motion":
            colour = PERFORMER_COLOURS.get(n["performer"], "#999999")
            lines.append(
                f'  {n["id"]} [shape=box, style="filled,rounded", fillcolor="{colour}", '
                f"fontcolor=white, label={_dot_string(n['text'])}];"
            )
        else:
            extra = ', penwidth=3, color="#d62728"' if n["goal"] else ""
            lines.append(
                f'  {n["id"]} [shape=ellipse, style=filled, fillcolor="{OBJECT_COLOUR}"'
                f"{extra}, label={_dot_string(_wrap(n['text']))}];"
            )
    for e in g["edges"]:
        lines.append(f"  {e['source']} -> {e['target']};")
    lines.append("}")
    return "\n".join(lines) + "\n"


def _wrap(text: str, width: int = 28) -> str:
    """Break a long object text into lines at spaces, for a readable node."""
    words, lines, line = text.split(" "), [], ""
    for w in words:
        if line and len(line) + 1 + len(w) > width:
            lines.append(line)
            line = w
        else:
            line = f"{line} {w}" if line else w
    lines.append(line)
    return "\n".join(lines)


def graphviz_available() -> bool:
    """Whether graphviz's ``dot`` program can be run (needed for SVG and PNG)."""
    import shutil

    return shutil.which("dot") is not None


def render(dot_text: str, fmt: str) -> bytes:
    """``dot_text`` drawn as ``fmt`` (``"dot"``, ``"svg"`` or ``"png"``).

    Raises
    ------
    GraphvizMissing
        For SVG or PNG when the ``dot`` program is not installed.
    ValueError
        For another format.
    """
    if fmt == "dot":
        return dot_text.encode("utf-8")
    if fmt not in FORMATS:
        raise ValueError(f"format must be one of {', '.join(FORMATS)}, not {fmt!r}")
    if not graphviz_available():
        raise GraphvizMissing(
            "drawing SVG or PNG needs graphviz's dot program (Debian package "
            "graphviz; scripts/setup.sh installs it); --dot needs nothing"
        )
    import graphviz

    return graphviz.Source(dot_text).pipe(format=fmt)


def render_tree(tree: TaskTree, path: os.PathLike | str, fmt: str | None = None) -> Path | None:
    """Draw ``tree`` into ``path`` as DOT, SVG or PNG (by ``fmt``, else the file's suffix).

    ``-`` writes to standard output.  A file is written atomically (a
    temporary file in the same folder, then renamed over it), and only
    over a regular file: nothing is lost or half-written on failure.

    Returns
    -------
    Path or None
        The file written (None for standard output).

    Raises
    ------
    GraphvizMissing
        For SVG or PNG without graphviz.
    ValueError
        For an unknown format, or when ``path`` exists and is not a regular file.
    OSError
        When the file cannot be written.
    """
    fmt = fmt or Path(str(path)).suffix.lstrip(".").lower()
    data = render(tree_dot(tree), fmt)
    if str(path) == "-":
        sys.stdout.flush()
        sys.stdout.buffer.write(data)
        sys.stdout.buffer.flush()
        return None
    return write_atomically(Path(path), data)


def write_atomically(target: Path, data: bytes) -> Path:
    """Write ``data`` to ``target`` through a temporary file renamed over it.

    Raises
    ------
    ValueError
        If ``target`` exists and is not a regular file (a folder, a device, a pipe).
    OSError
        If the folder cannot be written.
    """
    if target.exists() and not target.is_file():
        raise ValueError(f"{target} exists and is not a regular file; not replacing it")
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        os.chmod(tmp, 0o644)
        os.replace(tmp, target)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise
    return target

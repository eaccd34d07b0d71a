"""The explorer's web app: the page, its static files and the JSON HTTP API under it.

:func:`create_app` returns a Starlette application over one loaded
:class:`~foonlogic.kb.KnowledgeBase`.  The API (documented in
``docs/explore.md``) answers in the shapes of the command line's
``--json`` output: objects in the canonical form, units in the JSON
export's schema, task trees as ``foonlogic retrieve --json`` prints them
(with a few more keys), recordings as ``foonlogic log summary --json``.

Every error is JSON, ``{"error": message, "status": code}``: a malformed
request (bad JSON, a missing or ill-typed field, an unknown object or
profile) is a 4xx answer naming what was wrong, never a traceback; an
unexpected failure is a 500 with a one-line message (the traceback goes
to the server's log only).

Handlers are ``async`` and call Prolog directly: the knowledge base is
used from the one thread that runs the event loop (both Prolog bridges
want that), one request at a time.
"""

from __future__ import annotations

import logging
from collections.abc import Awaitable, Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from starlette.applications import Starlette
from starlette.exceptions import HTTPException
from starlette.requests import Request
from starlette.responses import FileResponse, JSONResponse, Response
from starlette.routing import Mount, Route
from starlette.staticfiles import StaticFiles

from ..errors import FoonError, QueryLimitError, UnknownLabelError
from ..inputs import unmatched_kitchen
from ..kb import EXAMPLES, KnowledgeBase
from ..model import Node
from ..objects_io import object_from_json, parse_objects, read_objects
from ..retrieval import describe_missing, plan_text, retrieve, success_table
from .index import LEVELS, FoonIndex
from .requests import (
    MAX_BODY,
    MAX_KITCHEN,
    ApiError,
    int_arg,
    json_body,
    kind,
    level_arg,
    node_arg,
)

__all__ = ["create_app", "Explorer", "ApiError", "MAX_BODY", "STATIC"]

log = logging.getLogger(__name__)

STATIC = Path(__file__).resolve().parent / "static"
"""The page, its script and style, and the vendored Cytoscape.js."""


@dataclass
class Explorer:
    """What the app serves: a loaded knowledge base and its index.

    Parameters
    ----------
    kb : KnowledgeBase
        Loaded; not changed by the app (profiles aside).
    kitchens : dict
        Kitchen name -> file, offered on the page (the bundled ones by default).
    robots : dict
        Robot profile name -> file, registered in ``kb`` at start.
    logs : Path
        The folder of run recordings (``.rrd``) the page can open.
    """

    kb: KnowledgeBase
    kitchens: dict[str, Path] = field(default_factory=dict)
    robots: dict[str, Path] = field(default_factory=dict)
    logs: Path = Path("logs")
    index: FoonIndex = field(init=False)

    def __post_init__(self) -> None:
        from ..weights import load_profile

        self.index = FoonIndex(self.kb)
        self.robots = {
            load_profile(self.kb, path, name=name): Path(path) for name, path in self.robots.items()
        }


def bundled_kitchens() -> dict[str, Path]:
    """The kitchen files that ship with foonlogic: ``kb/examples/**/*kitchen*.json``."""
    return {p.stem: p for p in sorted(EXAMPLES.rglob("*kitchen*.json"))}


def bundled_robots() -> dict[str, Path]:
    """The robot profiles that ship with foonlogic: ``kb/examples/robots/*.tsv``."""
    return {p.stem: p for p in sorted((EXAMPLES / "robots").glob("*.tsv"))}


# -- request parsing (the rest is in requests.py) ------------------------------------


def _known(explorer: Explorer, node: Node, level: int) -> Node:
    if not explorer.index.knows(node, level):
        near = [o["text"] for o in explorer.index.search(node.label, level, limit=5)]
        raise ApiError(
            404,
            f"no object {node.at_level(level)} at level {level} in this FOON"
            + (f"; did you mean: {'; '.join(near)}" if near else ""),
            nearest=near,
        )
    return node.at_level(level)


# -- handlers --------------------------------------------------------------------------


def _explorer(request: Request) -> Explorer:
    return request.app.state.explorer


async def page(request: Request) -> Response:
    return FileResponse(
        STATIC / "index.html", media_type="text/html; charset=utf-8", headers=_NO_STORE
    )


async def api_index(request: Request) -> Response:
    return JSONResponse(
        {"endpoints": [{"method": m, "path": p, "does": d} for m, p, d in ENDPOINTS]}
    )


async def summary(request: Request) -> Response:
    ex = _explorer(request)
    idx = ex.index
    return JSONResponse(
        {
            "stats": {
                str(level): {**idx.stats[level], "distinct_objects": idx.object_count(level)}
                for level in LEVELS
            },
            "sources": idx.sources,
            "kitchens": sorted(ex.kitchens),
            "robots": sorted(ex.robots),
            "recordings": str(ex.logs),
        }
    )


async def objects(request: Request) -> Response:
    ex = _explorer(request)
    q = request.query_params
    level = level_arg(q.get("level"))
    limit = int_arg(q.get("limit"), "limit", 50, 1, 1000)
    text = q.get("q", "")
    if len(text) > 500:
        raise ApiError(400, "'q' is longer than 500 characters")
    return JSONResponse(
        {
            "query": text,
            "level": level,
            "total": ex.index.count_matches(text, level),
            "objects": ex.index.search(text, level, limit),
        }
    )


async def neighbourhood(request: Request) -> Response:
    ex = _explorer(request)
    if request.method == "POST":
        body = await json_body(request)
        obj, level, limit = body.get("object"), body.get("level"), body.get("limit")
    else:
        q = request.query_params
        obj, level, limit = q.get("object"), q.get("level"), q.get("limit")
    if obj is None:
        raise ApiError(400, 'give the \'object\': {"label", "states", "ingredients"}')
    level = level_arg(level)
    limit = None if limit is None else int_arg(limit, "limit", 0, 1, 100_000)
    node = _known(ex, node_arg(obj), level)
    return JSONResponse(ex.index.neighbourhood(node, level, limit))


async def unit(request: Request) -> Response:
    ex = _explorer(request)
    raw = request.path_params["unit_id"]
    if not raw.isdigit():
        raise ApiError(400, f"a unit id is a whole number, not {raw!r}")
    d = ex.index.unit(int(raw))
    if d is None:
        raise ApiError(404, f"no unit {raw} in this FOON")
    return JSONResponse(d)


async def kitchens(request: Request) -> Response:
    ex = _explorer(request)
    name = request.path_params.get("name")
    if name is None:
        return JSONResponse({"kitchens": sorted(ex.kitchens)})
    if name not in ex.kitchens:
        raise ApiError(404, f"no kitchen {name!r}; known: {', '.join(sorted(ex.kitchens))}")
    return JSONResponse({"name": name, "objects": [_item_json(i) for i in _read_kitchen(ex, name)]})


def _item_json(item) -> dict:
    out = item.to_json()
    out["text"] = str(item)
    return out


def _read_kitchen(ex: Explorer, name: str) -> list:
    return read_objects(ex.kitchens[name])


def _kitchen(ex: Explorer, body: dict) -> list:
    if "kitchen_name" in body and body["kitchen_name"] is not None:
        name = body["kitchen_name"]
        if not isinstance(name, str) or name not in ex.kitchens:
            raise ApiError(404, f"no kitchen {name!r}; known: {', '.join(sorted(ex.kitchens))}")
        return _read_kitchen(ex, name)
    kitchen = body.get("kitchen")
    if kitchen is None:
        raise ApiError(400, "give a 'kitchen' (a list of objects) or a 'kitchen_name'")
    if isinstance(kitchen, str):  # the text of an uploaded file: JSON or FOON text
        if len(kitchen) > MAX_BODY:
            raise ApiError(413, "the kitchen is too large")
        try:
            items = parse_objects(kitchen, "kitchen")
        except FoonError as exc:
            raise ApiError(400, f"the kitchen: {_error_text(exc)}") from None
    elif isinstance(kitchen, list):
        items = []
        for i, v in enumerate(kitchen[: MAX_KITCHEN + 1]):
            try:
                items.append(object_from_json(v))
            except (ValueError, TypeError) as exc:
                raise ApiError(400, f"kitchen object {i + 1}: {exc}") from None
    else:
        raise ApiError(400, f"'kitchen' must be a list of objects, not {kind(kitchen)}")
    if len(items) > MAX_KITCHEN:
        raise ApiError(413, f"a kitchen holds at most {MAX_KITCHEN} objects")
    return items


def _error_text(exc: FoonError) -> str:
    from ..errors import FoonSyntaxError

    if isinstance(exc, FoonSyntaxError):
        return f"line {exc.line}: {exc.reason}"
    return str(exc)


_OPTIONS = {
    "goal",
    "kitchen",
    "kitchen_name",
    "method",
    "robot",
    "human_steps",
    "level",
    "timeout",
    "table",
}


async def retrieve_tree(request: Request) -> Response:
    ex = _explorer(request)
    fmt = request.query_params.get("format", "json")
    if fmt not in ("json", "dot", "svg", "png"):
        raise ApiError(400, f"'format' must be json, dot, svg or png, not {fmt!r}")
    body = await json_body(request)
    unknown = sorted(set(body) - _OPTIONS)
    if unknown:
        raise ApiError(
            400,
            f"unknown field(s) {', '.join(map(repr, unknown))}; the fields are "
            f"{', '.join(sorted(_OPTIONS))}",
        )
    if body.get("goal") is None:
        raise ApiError(400, 'give the \'goal\': {"label", "states", "ingredients"}')
    goal = node_arg(body["goal"], "goal")
    level = level_arg(body.get("level"))
    kitchen = _kitchen(ex, body)
    method = body.get("method", "optimal")
    if method not in ("optimal", "greedy"):
        raise ApiError(400, f"'method' must be optimal or greedy, not {method!r}")
    robot = body.get("robot")
    if robot is not None and robot not in ex.robots:
        raise ApiError(
            404, f"no robot profile {robot!r}; known: {', '.join(sorted(ex.robots)) or 'none'}"
        )
    m = body.get("human_steps", 0)
    if m != "auto":
        m = int_arg(m, "human_steps", 0, 0, 10_000)
    timeout = body.get("timeout", 10)
    if isinstance(timeout, bool) or not isinstance(timeout, (int, float)) or not 0 < timeout <= 60:
        raise ApiError(400, f"'timeout' must be a number of seconds from 0 to 60, not {timeout!r}")
    try:
        tree, table = _tree_and_table(
            ex,
            goal,
            kitchen,
            method,
            level,
            robot,
            m,
            float(timeout),
            bool(body.get("table", True)),
        )
    except UnknownLabelError as exc:
        raise ApiError(404, str(exc), nearest=list(getattr(exc, "nearest", ()) or ())) from None
    except QueryLimitError as exc:
        raise ApiError(422, str(exc)) from None
    except ValueError as exc:
        raise ApiError(400, str(exc)) from None
    if fmt != "json":
        return _drawing(tree, fmt)
    out = tree_json(tree, table)
    # as retrieve --json: the kitchen items no FOON object has, with the nearest labels
    out["unmatched_kitchen"] = [u.to_json() for u in unmatched_kitchen(ex.kb, kitchen)]
    return JSONResponse(out)


def _tree_and_table(ex: Explorer, goal, kitchen, method, level, robot, m, timeout, want_table):
    """The tree asked for and the success table (Fig. 7.5), the table computed once.

    With the optimal method the table's row M is the best tree with M
    human steps, so the tree is taken from it (for ``auto``, the row
    :func:`~foonlogic.retrieval.choose_human_steps` picks, as
    :func:`~foonlogic.retrieval.retrieve` does); otherwise, and when the
    table is empty (no tree: retrieval says what is missing) or shorter
    than M, the tree comes from :func:`~foonlogic.retrieval.retrieve`.
    """
    from ..retrieval import choose_human_steps

    if method == "optimal" and (want_table or m == "auto"):
        table = success_table(
            ex.kb, goal, kitchen, level=level, robot=robot, timeout=timeout, max_human_steps="best"
        )
        if table and m == "auto":
            return table[choose_human_steps(table)], (table if want_table else [])
        if table and m < len(table):
            return table[m], table
    else:
        table = []
    tree = retrieve(
        ex.kb,
        goal,
        kitchen,
        method=method,
        level=level,
        robot=robot,
        human_steps=m,
        timeout=timeout,
    )
    return tree, (table if want_table and tree.found else [])


def tree_json(tree, table) -> dict:
    """A task tree for the API: ``retrieve --json``'s shape and more.

    Each of ``steps`` (which carry their ``unit`` id, as everywhere) also
    has ``robot_rate`` and ``human_rate``; the tree has ``method``, ``level``, ``reason``,
    ``missing_alternatives``, ``explanation`` (why nothing was found, in
    words), ``text`` (the plan as the command line prints it), ``graph``
    (:func:`foonlogic.viz.tree_graph.tree_graph`) and ``table`` (as
    ``plan --json`` gives it: one task tree per number of human steps).
    """
    from ..viz.tree_graph import tree_graph

    out = tree.to_json()
    for d, s in zip(out["steps"], tree.steps, strict=True):
        d.update(robot_rate=s.robot_rate, human_rate=s.human_rate)
    out.update(
        method=tree.method,
        level=tree.level,
        reason=tree.reason,
        missing_alternatives=[[n.to_json() for n in alt] for alt in tree.missing_alternatives],
        explanation=describe_missing(tree),
        text=plan_text(tree),
        graph=tree_graph(tree) if tree.found else {"nodes": [], "edges": []},
        table=[t.to_json() for t in table],
    )
    return out


def _drawing(tree, fmt: str) -> Response:
    from ..viz.tree_graph import GraphvizMissing, render, tree_dot

    if not tree.found:
        raise ApiError(422, f"no task tree for {tree.goal}: {describe_missing(tree)}")
    try:
        data = render(tree_dot(tree), fmt)
    except GraphvizMissing as exc:
        raise ApiError(501, str(exc)) from None
    media = {"dot": "text/vnd.graphviz; charset=utf-8", "svg": "image/svg+xml", "png": "image/png"}[
        fmt
    ]
    return Response(
        data,
        media_type=media,
        headers={"Content-Disposition": f'attachment; filename="task-tree.{fmt}"'},
    )


async def recordings(request: Request) -> Response:
    ex = _explorer(request)
    folder = ex.logs
    files = []
    if folder.is_dir():
        for p in sorted(folder.glob("*.rrd"), key=lambda p: p.stat().st_mtime, reverse=True)[:500]:
            if p.is_file():
                files.append(
                    {"name": p.name, "bytes": p.stat().st_size, "modified": p.stat().st_mtime}
                )
    return JSONResponse({"folder": str(folder), "recordings": files})


async def recording(request: Request) -> Response:
    from ..recordings import read_recording

    ex = _explorer(request)
    name = request.path_params["name"]
    path = ex.logs / name
    if (
        "/" in name
        or "\\" in name
        or name.startswith(".")
        or not name.endswith(".rrd")
        or not path.is_file()
    ):
        raise ApiError(404, f"no recording {name!r} in {ex.logs}")
    try:
        rec = read_recording(path)
    except FoonError as exc:
        raise ApiError(422, f"{name}: {exc}") from None
    out = rec.to_json()
    out.update(name=name, properties=_plain(rec.properties), plan=tree_json(rec.tree, []))
    return JSONResponse(out)


def _plain(value):
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, (str, int, float, bool)) or value is None:
        return value
    return str(value)


ENDPOINTS = [
    ("GET", "/api/summary", "sizes per level, sources with their URLs, kitchens, robot profiles"),
    ("GET", "/api/objects?q=TEXT&level=1|2|3&limit=N", "objects whose text contains TEXT"),
    (
        "GET",
        "/api/neighbourhood?object=JSON&level=1|2|3[&limit=N]",
        "the units that make the object and those that use it, with their graph (POST: the "
        "same as a JSON body)",
    ),
    ("GET", "/api/units/ID", "one unit in the JSON export's schema, with source URLs"),
    ("GET", "/api/kitchens[/NAME]", "the bundled kitchens, or one kitchen's objects"),
    (
        "POST",
        "/api/retrieve[?format=json|dot|svg|png]",
        "the task tree for {goal, kitchen | kitchen_name, method, robot, human_steps, level}",
    ),
    ("GET", "/api/recordings[/NAME]", "the run recordings in the logs folder, or one read back"),
]

_NO_STORE = {"Cache-Control": "no-store"}


# -- errors ------------------------------------------------------------------------------


async def _api_error(request: Request, exc: ApiError) -> Response:
    return JSONResponse(
        {"error": exc.message, "status": exc.status, **exc.extra}, status_code=exc.status
    )


async def _http_error(request: Request, exc: HTTPException) -> Response:
    messages = {
        404: f"no such page: {request.url.path}",
        405: f"{request.method} is not allowed on {request.url.path}",
    }
    message = messages.get(exc.status_code, str(exc.detail))
    return JSONResponse(
        {"error": message, "status": exc.status_code},
        status_code=exc.status_code,
        headers=getattr(exc, "headers", None),
    )


async def _foon_error(request: Request, exc: FoonError) -> Response:
    return JSONResponse({"error": _error_text(exc), "status": 400}, status_code=400)


async def _unexpected(request: Request, exc: Exception) -> Response:
    log.error("explore: %s %s failed: %s", request.method, request.url.path, exc, exc_info=exc)
    return JSONResponse(
        {"error": f"internal error: {type(exc).__name__}: {exc}", "status": 500}, status_code=500
    )


class _HostCheck:
    """Refuse requests whose ``Host`` is not this machine (DNS rebinding) when bound to loopback."""

    LOCAL = {"127.0.0.1", "localhost", "[::1]", "::1"}

    def __init__(self, app, local_only: bool):
        self.app = app
        self.local_only = local_only

    async def __call__(self, scope, receive, send):
        if self.local_only and scope["type"] == "http":
            host = dict(scope["headers"]).get(b"host", b"").decode("latin-1")
            name = host.rsplit(":", 1)[0] if not host.startswith("[") else host.split("]")[0] + "]"
            if name not in self.LOCAL:
                response = JSONResponse(
                    {"error": f"refused: Host {host!r} is not this machine", "status": 403},
                    status_code=403,
                )
                await response(scope, receive, send)
                return
        await self.app(scope, receive, send)


def create_app(explorer: Explorer, *, local_only: bool = True):
    """The ASGI application serving ``explorer``.

    With ``local_only`` (the server is bound to a loopback address),
    requests that name another host in their ``Host`` header are refused
    (403), so that a web page elsewhere cannot reach the API through DNS
    rebinding.
    """
    routes = [
        Route("/", page),
        Route("/api", api_index),
        Route("/api/summary", summary),
        Route("/api/objects", objects),
        Route("/api/neighbourhood", neighbourhood, methods=["GET", "POST"]),
        Route("/api/units/{unit_id}", unit),
        Route("/api/kitchens", kitchens),
        Route("/api/kitchens/{name}", kitchens),
        Route("/api/retrieve", retrieve_tree, methods=["POST"]),
        Route("/api/recordings", recordings),
        Route("/api/recordings/{name}", recording),
        Mount("/static", app=StaticFiles(directory=STATIC), name="static"),
    ]
    # Each handler takes the class it is registered for (Starlette types them all as
    # taking Exception).
    handlers: dict[Any, Callable[[Request, Any], Awaitable[Response]]] = {
        ApiError: _api_error,
        HTTPException: _http_error,
        FoonError: _foon_error,
        Exception: _unexpected,
    }
    app = Starlette(routes=routes, exception_handlers=handlers)
    app.state.explorer = explorer
    return _HostCheck(app, local_only)

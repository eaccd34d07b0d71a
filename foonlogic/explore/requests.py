"""Reading the explorer's requests: the JSON body, its fields, and the error a bad one gets.

Every reader raises :class:`ApiError` (a 4xx status and a message naming
what was wrong), which :mod:`foonlogic.explore.api` answers as JSON.
"""

from __future__ import annotations

import json
from typing import Any

from starlette.requests import Request

from ..model import Node
from ..objects_io import object_from_json
from .index import LEVELS

__all__ = [
    "ApiError",
    "MAX_BODY",
    "MAX_KITCHEN",
    "json_body",
    "kind",
    "level_arg",
    "int_arg",
    "node_arg",
]

MAX_BODY = 2 * 1024 * 1024
"""The largest request body read (bytes); a larger one is answered 413."""

MAX_KITCHEN = 5000
"""The most objects a kitchen in a request may hold."""


class ApiError(Exception):
    """A request the API refuses: ``status`` (4xx) and a message for the user."""

    def __init__(self, status: int, message: str, **extra: Any):
        super().__init__(message)
        self.status = status
        self.message = message
        self.extra = extra


async def json_body(request: Request) -> dict:
    """The request's JSON object body (at most :data:`MAX_BODY` bytes)."""
    size = request.headers.get("content-length")
    if size is not None and (not size.isdigit() or int(size) > MAX_BODY):
        raise ApiError(413, f"the request body is larger than {MAX_BODY} bytes")
    chunks, total = [], 0
    async for chunk in request.stream():
        total += len(chunk)
        if total > MAX_BODY:
            raise ApiError(413, f"the request body is larger than {MAX_BODY} bytes")
        chunks.append(chunk)
    raw = b"".join(chunks)
    if not raw.strip():
        raise ApiError(400, "the request needs a JSON object body")
    try:
        value = json.loads(raw.decode("utf-8-sig"))
    except UnicodeDecodeError:
        raise ApiError(400, "the request body is not UTF-8 text") from None
    except json.JSONDecodeError as exc:
        raise ApiError(
            400,
            f"the request body is not valid JSON: {exc.msg} at line "
            f"{exc.lineno}, column {exc.colno}",
        ) from None
    if not isinstance(value, dict):
        raise ApiError(400, f"the request body must be a JSON object, not {kind(value)}")
    return value


def kind(value: Any) -> str:
    return {
        dict: "an object",
        list: "a list",
        str: "a string",
        bool: "true or false",
        type(None): "null",
        int: "a number",
        float: "a number",
    }.get(type(value), "a value")


def level_arg(value: Any) -> int:
    if value is None:
        return 3
    try:
        level = int(value)
    except (TypeError, ValueError):
        raise ApiError(400, f"'level' must be 1, 2 or 3, not {value!r}") from None
    if (
        level not in LEVELS
        or (isinstance(value, float) and value != level)
        or isinstance(value, bool)
    ):
        raise ApiError(400, f"'level' must be 1, 2 or 3, not {value!r}")
    return level


def int_arg(value: Any, name: str, default: int, lo: int, hi: int) -> int:
    if value is None:
        return default
    try:
        n = int(value)
    except (TypeError, ValueError):
        raise ApiError(400, f"'{name}' must be a whole number, not {value!r}") from None
    if isinstance(value, bool) or not lo <= n <= hi:
        raise ApiError(400, f"'{name}' must be a whole number from {lo} to {hi}, not {value!r}")
    return n


def node_arg(value: Any, what: str = "object") -> Node:
    if isinstance(value, str):
        try:
            value = json.loads(value)
        except json.JSONDecodeError as exc:
            raise ApiError(400, f"'{what}' is not valid JSON: {exc.msg}") from None
    try:
        item = object_from_json(value)
    except (ValueError, TypeError) as exc:
        raise ApiError(400, f"'{what}': {exc}") from None
    return item.as_node() if not isinstance(item, Node) else item

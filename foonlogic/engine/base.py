"""The engine protocol, engine selection and the reply decoding."""

from __future__ import annotations

import json
import logging
import os
import re
import shutil
from pathlib import Path
from typing import Any

from ..errors import (
    EngineError,
    FoonPathError,
    FoonSyntaxError,
    PrologError,
    QueryLimitError,
    UnknownLabelError,
)

__all__ = ["Engine", "get_engine", "kb_dir", "decode_reply", "NoSolution"]

log = logging.getLogger(__name__)

_ENGINE: Engine | None = None


class NoSolution(Exception):
    """Raised by :meth:`Engine.call` when the Prolog goal failed."""


def kb_dir() -> Path:
    """The folder of the Prolog modules (``$FOONLOGIC_KB`` or ``kb/``)."""
    env = os.environ.get("FOONLOGIC_KB")
    if env:
        return Path(env)
    return Path(__file__).resolve().parents[2] / "kb"


def project_swipl_bin() -> Path:
    """Where scripts/setup.sh installs SWI-Prolog for this checkout."""
    return Path(__file__).resolve().parents[2] / ".swipl" / "bin"


def ensure_swipl_on_path() -> None:
    """Put the project's SWI-Prolog first on PATH if it was built here."""
    bin_dir = project_swipl_bin()
    if (bin_dir / "swipl").exists():
        path = os.environ.get("PATH", "")
        if str(bin_dir) not in path.split(os.pathsep):
            os.environ["PATH"] = str(bin_dir) + os.pathsep + path
    if shutil.which("swipl") is None:
        raise EngineError("no swipl on PATH: run scripts/setup.sh (see README.md)")


def decode_reply(text: str | bytes) -> Any:
    """Turn a py_api reply into a value, or raise the matching error."""
    if isinstance(text, bytes):
        text = text.decode("utf-8")
    reply = json.loads(text)
    if reply.get("ok"):
        return reply.get("value")
    if reply.get("failed"):
        raise NoSolution()
    raise error_from_dict(reply.get("error") or {})


def error_from_dict(err: dict) -> Exception:
    """The Python exception for an error dict of ``py_api:error_dict/2``."""
    kind = err.get("type")
    message = err.get("message") or "Prolog error"
    if kind == "foon_syntax":
        return FoonSyntaxError(
            err.get("path", "?"),
            int(err.get("line", 0)),
            err.get("text", ""),
            err.get("reason", message),
        )
    if kind == "foon_path":
        path = err.get("path", "?")
        return FoonPathError(path, f"cannot read {path}: {err.get('reason') or message}")
    if kind == "existence":
        what = err.get("what", "")
        if err.get("kind") == "source_sink":
            return FoonPathError(what)
        if err.get("kind") in ("foon_label", "foon_goal", "foon_object"):
            return UnknownLabelError(what, tuple(err.get("nearest") or ()))
        if err.get("kind") == "foon_motion":
            return UnknownLabelError(what, tuple(err.get("nearest") or ()), kind="motion")
    if kind == "query_limit":
        return _query_limit_error(err.get("formal", ""), message)
    if kind in ("time_limit_exceeded", "resource_error") or "time_limit" in message:
        return QueryLimitError(message.strip())
    return PrologError(message, str(kind), err)


_QUERY_LIMIT = re.compile(r"query_limit\((time|depth),\s*([0-9.eE+-]+)\)")


def _query_limit_error(formal: str, message: str) -> QueryLimitError:
    """``query_limit(time, S)`` in words for a user, with no Prolog predicate or option names."""
    found = _QUERY_LIMIT.fullmatch(formal.strip())
    if not found:
        return QueryLimitError(message.strip())
    limit, value = found.group(1), float(found.group(2))
    shown = f"{value:g}"
    if limit == "time":
        text = f"the task tree search took longer than its time limit of {shown} s"
    else:
        text = f"the task tree search went deeper than its limit of {shown} units"
    return QueryLimitError(text, limit, value)


class Engine:
    """A Prolog bridge.

    Subclasses implement :meth:`_solve` and :meth:`_solve_all`, which
    call ``py_api:solve/4`` and ``py_api:solve_all/6`` with constant goal
    text and return the reply text.
    """

    name = "abstract"

    def call(self, store: str, name: str, args: dict | None = None) -> Any:
        """Run endpoint ``name`` once and return its value.

        Raises
        ------
        NoSolution
            If the goal failed.
        FoonError
            The matching subclass for an error Prolog raised.
        """
        text = json.dumps(args or {}, ensure_ascii=True)
        return decode_reply(self._solve(store, name, text))

    def call_all(
        self, store: str, name: str, args: dict | None = None, offset: int = 0, limit: int = -1
    ) -> list:
        """The values of the solutions ``offset+1 .. offset+limit`` (all: -1)."""
        text = json.dumps(args or {}, ensure_ascii=True)
        return decode_reply(self._solve_all(store, name, text, int(offset), int(limit)))

    def _solve(self, store: str, name: str, args_json: str) -> str:  # pragma: no cover
        raise NotImplementedError

    def _solve_all(
        self, store: str, name: str, args_json: str, offset: int, limit: int
    ) -> str:  # pragma: no cover
        raise NotImplementedError


def _load_engine(which: str) -> Engine:
    if which == "janus":
        from .janus_engine import JanusEngine

        return JanusEngine()
    if which == "pyswip":
        from .pyswip_engine import PyswipEngine

        return PyswipEngine()
    raise EngineError(f"FOONLOGIC_ENGINE must be 'janus' or 'pyswip', not {which!r}")


def get_engine() -> Engine:
    """The process's engine (one Prolog per process), made on first use.

    Raises
    ------
    EngineError
        If the chosen bridge (or, without a choice, both) cannot load.
    """
    global _ENGINE
    if _ENGINE is not None:
        return _ENGINE
    ensure_swipl_on_path()
    which = os.environ.get("FOONLOGIC_ENGINE", "").strip().lower()
    if which:
        _ENGINE = _load_engine(which)
        return _ENGINE
    try:
        _ENGINE = _load_engine("janus")
    except (ImportError, OSError, EngineError) as exc:
        log.warning("janus-swi could not load (%s); falling back to pyswip", exc)
        _ENGINE = _load_engine("pyswip")
    return _ENGINE

"""The janus-swi bridge (the default engine)."""

from __future__ import annotations

from ..errors import EngineError
from .base import Engine, kb_dir

__all__ = ["JanusEngine"]

_SOLVE = "py_api:solve(S, N, A, R)"
_SOLVE_ALL = "py_api:solve_all(S, N, A, O, L, R)"


class JanusEngine(Engine):
    """Calls ``py_api`` through janus-swi's ``query_once``."""

    name = "janus"

    def __init__(self) -> None:
        try:
            import janus_swi as janus
        except ImportError as exc:
            raise EngineError(f"janus-swi is not installed: {exc}") from exc
        self._janus = janus
        main = str(kb_dir() / "foon.pl")
        reply = janus.query_once("use_module(F)", {"F": main})
        if not reply.get("truth"):
            raise EngineError(f"could not load {main}")

    def _solve(self, store: str, name: str, args_json: str) -> str:
        reply = self._janus.query_once(_SOLVE, {"S": store, "N": name, "A": args_json})
        return reply["R"]

    def _solve_all(self, store: str, name: str, args_json: str, offset: int, limit: int) -> str:
        reply = self._janus.query_once(
            _SOLVE_ALL, {"S": store, "N": name, "A": args_json, "O": offset, "L": limit}
        )
        return reply["R"]

"""The pyswip bridge (the fallback engine).

pyswip's ``Prolog.query`` takes only goal text and ``consult`` pastes the
path into a goal, so this engine builds terms with ``Functor`` and
``Variable`` and runs them with ``Query``.  pyswip allows one open query
per process: each call opens one query and closes it before returning.
"""

from __future__ import annotations

from ..errors import EngineError
from .base import Engine, kb_dir

__all__ = ["PyswipEngine"]


def _text(value) -> str:
    if isinstance(value, bytes):
        return value.decode("utf-8")
    return str(value)


class PyswipEngine(Engine):
    """Calls ``py_api`` through pyswip's ``Functor``/``Query`` API."""

    name = "pyswip"

    def __init__(self) -> None:
        try:
            import pyswip
            from pyswip import Atom, Functor, Query, Variable
            from pyswip.easy import newModule
        except Exception as exc:  # pyswip raises plain errors when libswipl is missing
            raise EngineError(f"pyswip could not load SWI-Prolog: {exc}") from exc
        self._pyswip = pyswip
        self._Atom, self._Functor, self._Query, self._Variable = Atom, Functor, Query, Variable
        self._solve_f = Functor("solve", 4)
        self._solve_all_f = Functor("solve_all", 6)
        self._module = newModule(Atom("py_api"))
        main = str(kb_dir() / "foon.pl")
        if not self._once(Functor("use_module", 1)(main)):
            raise EngineError(f"could not load {main}")

    def _once(self, goal, module=None, read=None):
        """Run goal once; return ``read()`` (or True) if it succeeded, else None.

        Bindings vanish when the query closes, so ``read`` runs first.
        """
        query = self._Query(goal, module=module) if module is not None else self._Query(goal)
        # pyswip makes both staticmethods by assignment, which mypy does not follow: [misc]
        try:
            if not query.nextSolution():  # type: ignore[misc]
                return None
            return read() if read is not None else True
        finally:
            query.closeQuery()  # type: ignore[misc]

    def _run(self, functor, args) -> str:
        result = self._Variable()
        text = self._once(
            functor(*args, result), module=self._module, read=lambda: _text(result.value)
        )
        if text is None:
            raise EngineError("py_api failed, which it never should")
        return text

    def _solve(self, store: str, name: str, args_json: str) -> str:
        return self._run(self._solve_f, [store, name, args_json])

    def _solve_all(self, store: str, name: str, args_json: str, offset: int, limit: int) -> str:
        return self._run(self._solve_all_f, [store, name, args_json, offset, limit])

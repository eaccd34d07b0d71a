"""The only code that talks to SWI-Prolog.

Two bridges implement one :class:`~foonlogic.engine.base.Engine`:
janus-swi (the default) and pyswip (the fallback).  Choose one with the
environment variable ``FOONLOGIC_ENGINE`` (``janus`` or ``pyswip``);
without it, janus is used when it loads and pyswip otherwise.  Both call
the same two Prolog predicates of ``kb/api/py_api.pl`` with JSON text as
bound arguments, so they behave exactly alike.
"""

from __future__ import annotations

from .base import Engine, get_engine, kb_dir

__all__ = ["Engine", "get_engine", "kb_dir"]

"""Exceptions raised by foonlogic.

Every error of the library is a :class:`FoonError`; the subclasses name
what went wrong so that a caller can catch exactly that.

Examples
--------
>>> err = FoonSyntaxError("a.txt", 3, "S\\twhole",
...                       "a state line (S) must follow an object line (O)")
>>> str(err)
'a.txt:3: a state line (S) must follow an object line (O)\\n    S\\twhole'
>>> isinstance(err, FoonError)
True
"""

from __future__ import annotations

__all__ = [
    "FoonError",
    "FoonSyntaxError",
    "FoonPathError",
    "UnknownLabelError",
    "QueryLimitError",
    "EngineError",
    "PrologError",
    "shorten",
    "QUOTE_LIMIT",
]

QUOTE_LIMIT = 200
"""The most characters of a user's text that an error message quotes."""


def shorten(text: str, limit: int = QUOTE_LIMIT) -> str:
    """``text`` as an error message quotes it: at most ``limit`` characters and a note.

    Examples
    --------
    >>> shorten("knife")
    'knife'
    >>> shorten("x" * 1000, 10)
    'xxxxxxxxxx… (1000 characters)'
    """
    text = str(text)
    if len(text) <= limit:
        return text
    return f"{text[:limit]}… ({len(text)} characters)"


class FoonError(Exception):
    """Base class of every foonlogic error."""


class FoonSyntaxError(FoonError):
    """A FOON file is malformed.

    Parameters
    ----------
    path : str
        The file that holds the bad line.
    line : int
        Its line number, counting from 1.
    text : str
        The offending line as read (without its line end).
    reason : str
        What was wrong and what was expected.
    """

    def __init__(self, path: str, line: int, text: str, reason: str):
        self.path = path
        self.line = line
        self.text = text
        self.reason = reason
        super().__init__(f"{path}:{line}: {reason}\n    {text}")


class FoonPathError(FoonError):
    """A file or folder given to the knowledge base does not exist."""

    def __init__(self, path: str, message: str | None = None):
        self.path = path
        super().__init__(message or f"no such file or folder: {path}")


class UnknownLabelError(FoonError):
    """A label names nothing the knowledge base knows.

    Parameters
    ----------
    label : str
        The unknown label.
    nearest : tuple of str
        Known labels that are spelled most like it, best first.
    """

    def __init__(self, label: str, nearest: tuple[str, ...] = (), kind: str = "label"):
        self.label = label
        self.nearest = tuple(nearest)
        self.kind = kind
        hint = f"; did you mean: {', '.join(self.nearest)}?" if self.nearest else ""
        super().__init__(f"unknown {kind} {shorten(label)!r}{hint}")


class QueryLimitError(FoonError):
    """A query ran past its time or depth limit.

    Attributes
    ----------
    limit : str or None
        ``"time"`` or ``"depth"`` when known.
    value : float or None
        The limit: seconds for ``time``, units for ``depth``.
    """

    def __init__(self, message: str, limit: str | None = None, value: float | None = None):
        self.limit = limit
        self.value = value
        super().__init__(message)


class EngineError(FoonError):
    """No Prolog bridge could be loaded, or the bridge misbehaved."""


class PrologError(FoonError):
    """Prolog raised an error that has no narrower Python class.

    Attributes
    ----------
    type : str
        The error's kind as Prolog names it (``type_error``, ...).
    data : dict
        Everything Prolog said about the error.
    """

    def __init__(self, message: str, type: str = "prolog", data: dict | None = None):
        self.type = type
        self.data = dict(data or {})
        super().__init__(message)

"""The text of goal and kitchen files, read safely: limits, labels, JSON, FOON-text blocks.

What :mod:`foonlogic.objects_io` builds its objects from, and the rules
that need no object: a file is read to at most :data:`MAX_FILE_BYTES`
bytes and must be UTF-8; a string that names no file may be the objects
themselves (:func:`text_of`); a label is checked by :func:`check_label`;
JSON is read by :func:`load_json` with its numbers kept as text
(:class:`JsonNumber`: no number is valid, and converting a huge one would
raise), a key given twice remembered (:class:`RepeatedKeys`) and a nesting
deeper than :data:`MAX_JSON_DEPTH` one syntax error at its line;
FOON-text object blocks are read by :func:`parse_blocks`.  Every error
is an :class:`ObjectsError` or a :class:`~foonlogic.errors.FoonSyntaxError`
naming the file and the line or item; :func:`describe` and :func:`quoted`
show a value in a message.  The public names are re-exported by
:mod:`foonlogic.objects_io`, their documented home.
"""

from __future__ import annotations

import json
import os
import re
from pathlib import Path
from typing import Any

from .errors import QUOTE_LIMIT, FoonError, FoonSyntaxError, shorten
from .model import Node, State

__all__ = [
    "ObjectsError",
    "NoSuchObjectsFile",
    "MAX_FILE_BYTES",
    "MAX_LABEL_LENGTH",
    "MAX_STATES",
    "MAX_JSON_DEPTH",
    "check_label",
    "is_label",
    "load_json",
    "parse_blocks",
    "text_of",
    "describe",
    "quoted",
    "JsonNumber",
    "RepeatedKeys",
]

MAX_FILE_BYTES = 64 * 1024 * 1024
"""The largest goal or kitchen file read (64 MiB: a kitchen of 100,000 objects is about 10)."""

MAX_LABEL_LENGTH = 1000
"""The most characters of a label (of an object, a state, an ingredient or a container)."""

MAX_STATES = 1000
"""The most states, and the most ingredients, of one object."""

MAX_JSON_DEPTH = 100
"""How deep a goal or kitchen file's JSON may nest before it is refused unread (a file
in the forms above nests 4 deep; deeper files within the limit fail the object check)."""


# C0 and C1 controls, DEL, and the bidirectional-text controls (which reorder what a
# terminal shows: U+202E makes "gnp.exe" look like "exe.png"), and lone surrogates.
_BAD_CHARACTER = re.compile(
    "[\x00-\x1f\x7f-\x9f\u061c\u200e\u200f\u202a-\u202e\u2066-\u2069\ud800-\udfff]"
)
_INLINE_FOON = re.compile(r"\s*O\d*\t")


class ObjectsError(FoonError, ValueError):
    """A goal or kitchen file is not in any form foonlogic reads, or breaks a rule of it."""


class NoSuchObjectsFile(ObjectsError):
    """A path names no file, and the text is not inline objects either."""


def check_label(text: Any, where: str) -> str:
    """``text`` if it may be a label; else an :class:`ObjectsError` saying ``where: ...``.

    A label is a non-empty string of at most :data:`MAX_LABEL_LENGTH`
    characters, with no control character, no bidirectional-text control
    and no lone surrogate.
    """
    if not isinstance(text, str):
        raise ObjectsError(f"{where}: expected a string, not {describe(text)}")
    if not text.strip():
        raise ObjectsError(f"{where}: expected a label, not an empty string")
    if len(text) > MAX_LABEL_LENGTH:
        raise ObjectsError(
            f"{where}: a label of {len(text):,} characters is longer than the "
            f"{MAX_LABEL_LENGTH:,} a label may have ({describe(text)})"
        )
    bad = _BAD_CHARACTER.search(text)
    if bad:
        char = bad.group()
        if "\ud800" <= char <= "\udfff":
            what = "a lone surrogate (a JSON \\u escape of half a character pair)"
        elif (
            char in "\u061c\u200e\u200f"
            or "\u202a" <= char <= "\u202e"
            or "\u2066" <= char <= "\u2069"
        ):
            what = "a bidirectional-text control"
        else:
            what = "a control character"
        raise ObjectsError(
            f"{where}: {what} U+{ord(char):04X} at character {bad.start() + 1} of {describe(text)}"
        )
    return text


class JsonNumber:
    """A JSON number as its text: no number is valid in a goal or kitchen file, and
    converting a 100,000-digit one would raise (Python limits int() to 4,300 digits)."""

    __slots__ = ("text",)

    def __init__(self, text: str) -> None:
        self.text = text


class RepeatedKeys(dict):
    """A JSON object in which a key was given twice (``repeated`` is the first such)."""

    repeated: str = ""


def _pairs(pairs: list[tuple[str, Any]]) -> dict:
    value = dict(pairs)
    if len(value) == len(pairs):
        return value
    seen: set[str] = set()
    out = RepeatedKeys(value)
    out.repeated = next(k for k, _ in pairs if k in seen or seen.add(k))  # type: ignore[func-returns-value]
    return out


def load_json(text: str, name: str) -> Any:
    try:
        return json.loads(
            text,
            parse_int=JsonNumber,
            parse_float=JsonNumber,
            parse_constant=JsonNumber,
            object_pairs_hook=_pairs,
        )
    except json.JSONDecodeError as exc:
        raise _json_error(name, text, exc) from None
    except RecursionError:
        raise _depth_error(name, text) from None


def _depth_error(name: str, text: str) -> FoonSyntaxError:
    """The error for JSON nested past :data:`MAX_JSON_DEPTH`, at the line where it does."""
    depth, at = 0, 0
    for m in re.finditer(r'"[^"\\]*(?:\\.[^"\\]*)*"|[][{}]', text):
        tok = m.group()
        if tok in "[{":
            depth += 1
            if depth > MAX_JSON_DEPTH:
                at = m.start()
                break
        elif tok in "]}":
            depth -= 1
    n = text.count("\n", 0, at) + 1
    start = text.rfind("\n", 0, at) + 1
    end = text.find("\n", at)
    line = text[start : end if end >= 0 else len(text)]
    return FoonSyntaxError(
        name,
        n,
        shorten(line),
        f"JSON nested more than {MAX_JSON_DEPTH} deep (a goal or kitchen "
        "file nests 4 deep: a list of objects, their states, a state "
        "with a relative object)",
    )


def describe(value: Any) -> str:
    """``value`` as a message names it, shortened."""
    if isinstance(value, JsonNumber):
        if len(value.text) > 40:
            return f"a number of {len(value.text):,} characters"
        return f"the number {value.text}"
    if isinstance(value, bool):
        return "true" if value else "false"
    if value is None:
        return "null"
    if isinstance(value, str):
        return f"the string {quoted(value)}"
    if isinstance(value, list):
        return f"a list of {len(value)}" if value else "an empty list"
    if isinstance(value, dict):
        return "an object"
    return type(value).__name__


def quoted(text: str, limit: int = 60) -> str:
    """``text`` in double quotes, shortened, its control characters escaped as ``\\uXXXX``."""
    short = shorten(text, limit)
    return '"' + _BAD_CHARACTER.sub(lambda m: f"\\u{ord(m.group()):04x}", short) + '"'


def is_label(text: Any) -> bool:
    """Whether ``text`` passes :func:`check_label` (the fast path: no message is made)."""
    return (
        isinstance(text, str)
        and 0 < len(text) <= MAX_LABEL_LENGTH
        and not text.isspace()
        and _BAD_CHARACTER.search(text) is None
    )


def _json_error(name: str, text: str, exc: json.JSONDecodeError) -> FoonSyntaxError:
    """The syntax error for ``exc``: its line, or the last line if the text ends too soon.

    ``json`` counts a line after the last line end, so an error at the end of
    ``'{\\n'`` is on a line 2 that holds nothing; the error then names the
    last line that holds something and says the text ended.  A long line is
    shown as the :data:`~foonlogic.errors.QUOTE_LIMIT` characters around the
    error, with its column.
    """
    lines = text.split("\n")
    if exc.pos < len(text.rstrip()):
        n = exc.lineno
        line = lines[n - 1].rstrip("\r") if n <= len(lines) else ""
        where = f" (column {exc.colno})" if len(line) > QUOTE_LIMIT else ""
        return FoonSyntaxError(
            name, n, _around(line, exc.colno), f"not valid JSON: {exc.msg}{where}"
        )
    n = max(i for i, line in enumerate(lines, start=1) if line.strip())
    line = lines[n - 1].rstrip("\r")
    return FoonSyntaxError(
        name,
        n,
        _around(line, len(line)),
        f"not valid JSON: {exc.msg} (the file ends before the JSON does)",
    )


def _around(line: str, column: int) -> str:
    """At most :data:`~foonlogic.errors.QUOTE_LIMIT` characters of ``line`` around ``column``."""
    if len(line) <= QUOTE_LIMIT:
        return line
    start = max(0, min(column - 1 - QUOTE_LIMIT // 2, len(line) - QUOTE_LIMIT))
    end = start + QUOTE_LIMIT
    return ("…" if start else "") + line[start:end] + ("…" if end < len(line) else "")


def text_of(source: os.PathLike | str) -> tuple[str, str]:
    """The text of the file ``source`` names (or ``source`` itself, inline), and its name.

    A FIFO or a character device is read too, to :data:`MAX_FILE_BYTES`
    (``--kitchen <(jq ... kitchen.json)`` passes ``/dev/fd/63``); a folder
    is an error.
    """
    path = Path(source)
    try:
        is_dir = path.is_dir()
        readable = not is_dir and path.exists()
    except (OSError, ValueError):  # an inline text too long for a file name, or with a NUL
        is_dir = readable = False
    if is_dir and not (isinstance(source, str) and _looks_inline(source)):
        raise ObjectsError(f"{path} is a folder, not a goal or kitchen file")
    if readable:
        return _decoded(_read_bounded(path), str(path)), str(path)
    if isinstance(source, str) and _looks_inline(source):
        return source, "<inline>"
    raise NoSuchObjectsFile(f"no such file: {shorten(str(source))}")


def _looks_inline(text: str) -> bool:
    return text.lstrip().startswith(("{", "[")) or bool(_INLINE_FOON.match(text)) or "\n" in text


def _read_bounded(path: Path) -> bytes:
    """The bytes of ``path``, refused past :data:`MAX_FILE_BYTES` (read no further)."""
    too_big = ObjectsError(
        f"{path}: more than a goal or kitchen file may hold ({MAX_FILE_BYTES // 2**20} MiB)"
    )
    try:
        if path.is_file() and path.stat().st_size > MAX_FILE_BYTES:
            raise too_big
        with open(path, "rb") as f:
            raw = f.read(MAX_FILE_BYTES + 1)
    except OSError as exc:
        raise ObjectsError(f"cannot read {path}: {exc.strerror or exc}") from None
    if len(raw) > MAX_FILE_BYTES:
        raise too_big
    return raw


def _decoded(raw: bytes, name: str) -> str:
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        n = raw.count(b"\n", 0, exc.start) + 1
        line = raw.split(b"\n")[n - 1].rstrip(b"\r").decode("utf-8", errors="replace")
        raise FoonSyntaxError(
            name,
            n,
            shorten(line),
            f"not UTF-8 text (byte 0x{raw[exc.start]:02x} at offset "
            f"{exc.start}); save the file as UTF-8",
        ) from None


def parse_blocks(text: str, name: str) -> tuple[list[Node], set[int]]:
    """The objects of FOON-text object blocks, and the positions of those without states."""
    objects: list[Node] = []
    label_only: set[int] = set()
    current: list | None = None  # [label, states, ingredients]

    def close() -> None:
        if current is not None:
            if not current[1] and not current[2]:
                label_only.add(len(objects))
            objects.append(Node(current[0], tuple(current[1]), tuple(current[2])))

    def label(text: str, n: int, line: str, what: str) -> str:
        try:
            return check_label(text, what)
        except ObjectsError as exc:
            raise FoonSyntaxError(name, n, shorten(line), str(exc)) from None

    for n, raw in enumerate(text.splitlines(), start=1):
        line = raw.rstrip(" \t\r")
        if not line or line.startswith("#") or line.startswith("//"):
            if line.startswith("//"):
                close()
                current = None
            continue
        fields = [f.strip(" ") for f in line.split("\t")]
        kind = fields[0][:1]
        if kind not in ("O", "S") or not (fields[0][1:] == "" or fields[0][1:].isdigit()):
            if kind == "M":
                raise FoonSyntaxError(
                    name, n, shorten(line), "an object file holds O and S lines only, not motions"
                )
            raise FoonSyntaxError(
                name, n, shorten(line), "expected an object line (O) or a state line (S)"
            )
        if len(fields) < 2 or not fields[1]:
            raise FoonSyntaxError(
                name, n, shorten(line), f"a {kind} line needs a label after its tab"
            )
        if kind == "O":
            close()
            current = [label(fields[1], n, line, "the object's label"), [], []]
            continue
        if current is None:
            raise FoonSyntaxError(
                name, n, shorten(line), "a state line (S) must follow an object line (O)"
            )
        related = None
        for extra in fields[2:]:
            if not extra:
                continue
            if extra.startswith("{") and extra.endswith("}"):
                current[2].extend(
                    label(p.strip(), n, line, "an ingredient")
                    for p in extra[1:-1].split(",")
                    if p.strip()
                )
            elif extra.startswith("[") and extra.endswith("]"):
                related = extra[1:-1].strip() or None
                if related is not None:
                    related = label(related, n, line, "the related object")
            else:
                raise FoonSyntaxError(
                    name,
                    n,
                    shorten(line),
                    "expected {ingredients} or [related object] after the "
                    f"state label, not '{shorten(extra)}'",
                )
        current[1].append(State(label(fields[1], n, line, "the state's label"), related))
        if len(current[1]) > MAX_STATES or len(current[2]) > MAX_STATES:
            raise FoonSyntaxError(
                name,
                n,
                shorten(line),
                f"the object has more than {MAX_STATES:,} states or "
                "ingredients, the most one may have",
            )
    close()
    if not objects:
        raise ObjectsError(f"{name}: no objects found")
    return objects, label_only

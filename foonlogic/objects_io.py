"""Reading goals and kitchens: JSON (canonical and course form) and FOON text.

A goal or kitchen file holds objects in one of three forms:

- the **canonical** JSON form ``{"label", "states", "ingredients"}``,
  where a state is a string or ``{"label", "relative"}`` and every state
  of the object is listed (see :class:`foonlogic.model.Node`);
- the **course** form used by FOON course tools for ``kitchen.json`` and
  ``goal_nodes.json``, recognised by its ``container`` key:
  ``{"label", "states", "ingredients", "container"}``, where ``states``
  holds only the plain states, ``ingredients`` what the object's
  ``{...}`` state holds and ``container`` the related object of its
  ``[...]`` state (or null) -- read into a :class:`CourseObject`;
- **FOON text** object blocks: ``O`` lines with their ``S`` lines, in
  either dialect, optionally separated by ``//``.

A JSON file holds one object or a list of objects (the two forms may be
mixed).  In a kitchen, ``"unlimited": true`` on an object marks an item
that never runs out (faucet water, salt in a shaker; read into an
:class:`Unlimited`), see ``docs/semantics.md``; an object listed twice
is two objects (two bowls).

Every object is checked before it is used, and a file that breaks a rule
is one :class:`ObjectsError` (or :class:`~foonlogic.errors.FoonSyntaxError`
for text that is not JSON) naming the file, the item and the key:
``kitchen.json: item 2: states: expected a list of states, not the number
5``.  The rules: only the keys of the object's form (a misspelt ``"stats"``
is an error, not an object without states); ``label`` a non-empty string of
at most :data:`MAX_LABEL_LENGTH` characters without control characters,
bidirectional-text controls or lone surrogates (the same for every state,
ingredient and container); ``states`` and ``ingredients`` lists (a single
string is one state or one ingredient) of at most :data:`MAX_STATES`
entries; no numbers, no key given twice; a file of at most
:data:`MAX_FILE_BYTES` bytes.  Nothing the reader meets raises anything
else: numbers of any length, JSON nested to any depth and the escape of a
lone surrogate (``"\\ud800"``) are errors like the others.  Messages quote at
most :data:`~foonlogic.errors.QUOTE_LIMIT` characters of what they show.

Examples
--------
>>> objs = parse_objects('[{"label": "knife", "states": ["clean"], "ingredients": []},'
...                      ' {"label": "Onion", "states": ["whole"], "ingredients": [],'
...                      '  "container": "bowl"}]')
>>> [str(o) for o in objs]
['knife [clean]', 'onion [whole] (in bowl)']
>>> [str(o) for o in parse_objects("O\\tbowl\\nS\\tcontains\\t{egg,salt}\\nS\\ton\\t[table]\\n")]
['bowl [contains, on [table]] {egg, salt}']
"""

from __future__ import annotations

import difflib
import json
import os
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .errors import QUOTE_LIMIT, FoonError, FoonSyntaxError, shorten
from .model import Node, State

__all__ = ["CourseObject", "Unlimited", "KitchenItem", "ObjectsFile", "object_from_json",
           "object_to_json",
           "parse_objects", "parse_objects_file", "load_objects", "read_objects", "read_goals",
           "check_label", "ObjectsError", "NoSuchObjectsFile", "MAX_FILE_BYTES",
           "MAX_LABEL_LENGTH", "MAX_STATES", "MAX_JSON_DEPTH"]

MAX_FILE_BYTES = 64 * 1024 * 1024
"""The largest goal or kitchen file read (64 MiB: a kitchen of 100,000 objects is about 10)."""

MAX_LABEL_LENGTH = 1000
"""The most characters of a label (of an object, a state, an ingredient or a container)."""

MAX_STATES = 1000
"""The most states, and the most ingredients, of one object."""

MAX_JSON_DEPTH = 100
"""How deep a goal or kitchen file's JSON may nest before it is refused unread (a file
in the forms above nests 4 deep; deeper files within the limit fail the object check)."""

_CANONICAL_KEYS = ("label", "states", "ingredients", "unlimited")
_COURSE_KEYS = ("label", "states", "ingredients", "container", "unlimited")
_STATE_KEYS = ("label", "relative")
# C0 and C1 controls, DEL, and the bidirectional-text controls (which reorder what a
# terminal shows: U+202E makes "gnp.exe" look like "exe.png"), and lone surrogates.
_BAD_CHARACTER = re.compile("[\x00-\x1f\x7f-\x9f\u061c\u200e\u200f\u202a-\u202e"
                            "\u2066-\u2069\ud800-\udfff]")
_INLINE_FOON = re.compile(r"\s*O\d*\t")


class ObjectsError(FoonError, ValueError):
    """A goal or kitchen file is not in any form foonlogic reads, or breaks a rule of it."""


class NoSuchObjectsFile(ObjectsError):
    """A path names no file, and the text is not inline objects either."""


@dataclass(frozen=True)
class CourseObject:
    """An object in the course form of FOON course tools.

    It stands for a FOON object when the labels agree in lower case, the
    plain states (state lines without ``{...}`` or ``[...]``) are
    ``states``, the ingredients are ``ingredients`` and ``container`` is
    the related object of a ``[...]`` state (None: there is none); see
    ``kitchen_item_matches/3`` in ``kb/retrieval/matching.pl`` for levels 1 and 2.
    """

    label: str
    states: tuple[str, ...] = ()
    ingredients: tuple[str, ...] = ()
    container: str | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "label", self.label.lower())
        object.__setattr__(self, "states", tuple(sorted(set(self.states))))
        object.__setattr__(self, "ingredients", tuple(sorted(set(self.ingredients))))

    def to_json(self) -> dict:
        """The course JSON form, ``container`` included (null when None)."""
        return {"label": self.label, "states": list(self.states),
                "ingredients": list(self.ingredients), "container": self.container}

    @classmethod
    def from_json(cls, value: Any) -> CourseObject:
        """Read a course-form object (a dict with a ``container`` key).

        Raises
        ------
        ValueError
            If ``value`` breaks a rule of the form (see the module's notes).
        """
        item, _ = _checked_item(value, "object", course=True)
        if isinstance(item, Unlimited):         # the flag is the kitchen's, not the object's
            item = item.item
        assert isinstance(item, CourseObject)
        return item

    def as_node(self) -> Node:
        """The closest canonical node: the container as a state ``in [container]``."""
        states = tuple(State(s) for s in self.states)
        if self.container is not None:
            states += (State("in", self.container),)
        return Node(self.label, states, self.ingredients)

    def __str__(self) -> str:
        text = str(Node(self.label, tuple(State(s) for s in self.states), self.ingredients))
        if self.container is not None:
            text += f" (in {self.container})"
        return text


@dataclass(frozen=True)
class Unlimited:
    """A kitchen item that never runs out: ``"unlimited": true`` in a kitchen file.

    Using it up (a unit that changes it, see ``docs/semantics.md``) leaves
    it in the kitchen: water from a faucet, salt from a shaker.

    Examples
    --------
    >>> water = object_from_json({"label": "water", "states": [{"label": "in",
    ...                           "relative": "faucet"}], "unlimited": True})
    >>> str(water), water.to_json()["unlimited"]
    ('water [in [faucet]] (unlimited)', True)
    """

    item: Node | CourseObject

    @property
    def label(self) -> str:
        return self.item.label

    def as_node(self) -> Node:
        """The item's node (see :meth:`CourseObject.as_node`)."""
        return self.item if isinstance(self.item, Node) else self.item.as_node()

    def to_json(self) -> dict:
        """The item's JSON form with ``"unlimited": true``."""
        return {**self.item.to_json(), "unlimited": True}

    def __str__(self) -> str:
        return f"{self.item} (unlimited)"


KitchenItem = Node | CourseObject | Unlimited
"""What a kitchen holds and what a goal names: a node or a course-form object
(a kitchen item may be :class:`Unlimited`)."""


@dataclass(frozen=True)
class ObjectsFile:
    """The objects of a goal or kitchen file, with where they came from.

    Parameters
    ----------
    name : str
        The file's path, or ``<inline>`` for text given in its place;
        messages about an item say ``NAME: item N`` (N counting from 1).
    items : tuple
        The objects, in the file's order.
    is_list : bool
        Whether the file holds a list (a JSON list, or several FOON-text
        object blocks) rather than one object.
    label_only : frozenset of int
        The positions (from 0) of the objects given by their label alone:
        a JSON object with no ``states``, ``ingredients`` or ``container``
        key, or an object block without state lines.  A goal given so
        stands for the FOON object of that label (:mod:`foonlogic.inputs`).
    """

    name: str
    items: tuple[KitchenItem, ...]
    is_list: bool = True
    label_only: frozenset[int] = frozenset()

    def where(self, index: int) -> str:
        """``NAME: item N`` for the item at position ``index`` (from 0)."""
        return f"{self.name}: item {index + 1}"


def object_from_json(value: Any) -> KitchenItem:
    """A :class:`Node` or, for a dict with a ``container`` key, a :class:`CourseObject`.

    With ``"unlimited": true`` the object comes as an :class:`Unlimited`.

    Raises
    ------
    ValueError
        If ``value`` is neither form, or breaks a rule of its form (an
        :class:`ObjectsError`, which is a ValueError too, says which).
    """
    item, _ = _checked_item(value, "object")
    return item


def object_to_json(item: KitchenItem | str) -> dict:
    """The JSON form of a kitchen item (a string is a bare label)."""
    if isinstance(item, str):
        return Node(item).to_json()
    return item.to_json()


def parse_objects(text: str, name: str = "<objects>") -> list[KitchenItem]:
    """Parse objects from JSON text or FOON-text object blocks.

    Raises
    ------
    FoonSyntaxError
        For malformed JSON (with its line) or a malformed object block.
    ObjectsError
        For JSON that holds something other than objects, or objects that
        break a rule (see the module's notes).
    """
    return list(parse_objects_file(text, name).items)


def parse_objects_file(text: str, name: str = "<objects>") -> ObjectsFile:
    """Like :func:`parse_objects`, keeping the file's name and shape (:class:`ObjectsFile`)."""
    text = text.removeprefix("\ufeff")         # a byte order mark is no part of the text
    stripped = text.lstrip()
    if not stripped:
        raise FoonSyntaxError(name, 1, "", "the file is empty: expected JSON objects or "
                                           "FOON-text object blocks (O and S lines)")
    if stripped.startswith(("{", "[")):
        value = _load_json(text, name)
        if isinstance(value, list):
            values, is_list = value, True
        elif isinstance(value, dict):
            values, is_list = [value], False
        else:
            raise ObjectsError(f"{name}: expected an object or a list of objects, not "
                               f"{_what(value)}")
        items, label_only = [], set()
        for i, v in enumerate(values):
            item, bare = _checked_item(v, f"{name}: item {i + 1}")
            items.append(item)
            if bare:
                label_only.add(i)
        return ObjectsFile(name, tuple(items), is_list, frozenset(label_only))
    objects, label_only = _parse_blocks(text, name)
    return ObjectsFile(name, tuple(objects), len(objects) != 1, frozenset(label_only))


def check_label(text: Any, where: str) -> str:
    """``text`` if it may be a label; else an :class:`ObjectsError` saying ``where: ...``.

    A label is a non-empty string of at most :data:`MAX_LABEL_LENGTH`
    characters, with no control character, no bidirectional-text control
    and no lone surrogate.
    """
    if not isinstance(text, str):
        raise ObjectsError(f"{where}: expected a string, not {_what(text)}")
    if not text.strip():
        raise ObjectsError(f"{where}: expected a label, not an empty string")
    if len(text) > MAX_LABEL_LENGTH:
        raise ObjectsError(f"{where}: a label of {len(text):,} characters is longer than the "
                           f"{MAX_LABEL_LENGTH:,} a label may have ({_what(text)})")
    bad = _BAD_CHARACTER.search(text)
    if bad:
        char = bad.group()
        if "\ud800" <= char <= "\udfff":
            what = "a lone surrogate (a JSON \\u escape of half a character pair)"
        elif char in "\u061c\u200e\u200f" or "\u202a" <= char <= "\u202e" \
                or "\u2066" <= char <= "\u2069":
            what = "a bidirectional-text control"
        else:
            what = "a control character"
        raise ObjectsError(f"{where}: {what} U+{ord(char):04X} at character {bad.start() + 1} "
                           f"of {_what(text)}")
    return text


class _Number:
    """A JSON number as its text: no number is valid in a goal or kitchen file, and
    converting a 100,000-digit one would raise (Python limits int() to 4,300 digits)."""

    __slots__ = ("text",)

    def __init__(self, text: str) -> None:
        self.text = text


class _Repeated(dict):
    """A JSON object in which a key was given twice (``repeated`` is the first such)."""

    repeated: str = ""


def _pairs(pairs: list[tuple[str, Any]]) -> dict:
    value = dict(pairs)
    if len(value) == len(pairs):
        return value
    seen: set[str] = set()
    out = _Repeated(value)
    out.repeated = next(k for k, _ in pairs if k in seen or seen.add(k))  # type: ignore[func-returns-value]
    return out


def _load_json(text: str, name: str) -> Any:
    try:
        return json.loads(text, parse_int=_Number, parse_float=_Number, parse_constant=_Number,
                          object_pairs_hook=_pairs)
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
    line = text[start:end if end >= 0 else len(text)]
    return FoonSyntaxError(name, n, shorten(line),
                           f"JSON nested more than {MAX_JSON_DEPTH} deep (a goal or kitchen "
                           "file nests 4 deep: a list of objects, their states, a state "
                           "with a relative object)")


def _what(value: Any) -> str:
    """``value`` as a message names it, shortened."""
    if isinstance(value, _Number):
        if len(value.text) > 40:
            return f"a number of {len(value.text):,} characters"
        return f"the number {value.text}"
    if isinstance(value, bool):
        return "true" if value else "false"
    if value is None:
        return "null"
    if isinstance(value, str):
        return f"the string {_quoted(value)}"
    if isinstance(value, list):
        return f"a list of {len(value)}" if value else "an empty list"
    if isinstance(value, dict):
        return "an object"
    return type(value).__name__


def _quoted(text: str, limit: int = 60) -> str:
    """``text`` in double quotes, shortened, its control characters escaped as ``\\uXXXX``."""
    short = shorten(text, limit)
    return '"' + _BAD_CHARACTER.sub(lambda m: f"\\u{ord(m.group()):04x}", short) + '"'


def _key_error(key: str, known: tuple[str, ...], where: str, what: str) -> ObjectsError:
    near = difflib.get_close_matches(key, known, n=1, cutoff=0.6)
    hint = f" (did you mean \"{near[0]}\"?)" if near else ""
    return ObjectsError(f"{where}: unknown key {_quoted(key)}{hint}; {what} has the keys "
                        f"{', '.join(known)}")


def _is_label(text: Any) -> bool:
    """Whether ``text`` passes :func:`check_label` (the fast path: no message is made)."""
    return (isinstance(text, str) and 0 < len(text) <= MAX_LABEL_LENGTH and not text.isspace()
            and _BAD_CHARACTER.search(text) is None)


def _labels(values: list, where: str, what: str) -> list[str]:
    """``values`` if each is a label; else the error of the first that is not."""
    for i, x in enumerate(values):
        if not _is_label(x):
            check_label(x, f"{where}: {what} {i + 1}")
    return values


def _checked_item(value: Any, where: str, course: bool | None = None
                  ) -> tuple[KitchenItem, bool]:
    """The object ``value`` stands for, and whether it gave its label alone.

    ``course`` None: the course form when ``value`` has a ``container`` key.
    Messages are made only when something is wrong (a kitchen may hold
    100,000 objects).
    """
    if not isinstance(value, dict):
        raise ObjectsError(f"{where}: expected an object such as "
                           f'{{"label": "bowl", "states": ["empty"]}}, not {_what(value)}')
    if course is None:
        course = "container" in value
    known = _COURSE_KEYS if course else _CANONICAL_KEYS
    for key in value:
        if key not in known:
            check_label(key, f"{where}: a key")
            raise _key_error(key, known, where, "a course-form object" if course
                             else "an object")
    if isinstance(value, _Repeated):
        raise ObjectsError(f"{where}: {value.repeated}: the key is given twice")
    if "label" not in value:
        raise ObjectsError(f"{where}: label: missing (every object has a label)")
    label = value["label"]
    if not _is_label(label):
        check_label(label, f"{where}: label")
    states = _entries(value.get("states"), where, "states", "state")
    ingredients = _labels(_entries(value.get("ingredients"), where, "ingredients", "ingredient"),
                          f"{where}: ingredients", "ingredient")
    bare = "states" not in value and "ingredients" not in value and "container" not in value
    unlimited = value.get("unlimited", False)
    if not isinstance(unlimited, bool):
        raise ObjectsError(f"{where}: unlimited: expected true or false, not {_what(unlimited)}")
    item: KitchenItem
    if course:
        plain = _labels(states, f"{where}: states", "state")
        container = value.get("container")
        if container is not None and not _is_label(container):
            check_label(container, f"{where}: container")
        item = CourseObject(label, tuple(plain), tuple(ingredients), container)
    else:
        item = Node(label, tuple(_state(x, where, i) for i, x in enumerate(states)),
                    tuple(ingredients))
    return (Unlimited(item) if unlimited else item), bare


def _entries(value: Any, where: str, key: str, what: str) -> list:
    """The entries of a ``states`` or ``ingredients`` value: null/absent none, a string one."""
    if value is None:
        return []
    if isinstance(value, str):
        return [value]
    if not isinstance(value, list):
        raise ObjectsError(f"{where}: {key}: expected a list of {what}s (or one {what} as a "
                           f"string), not {_what(value)}")
    if len(value) > MAX_STATES:
        raise ObjectsError(f"{where}: {key}: {len(value):,} {what}s are more than the "
                           f"{MAX_STATES:,} an object may have")
    return value


def _state(value: Any, item: str, index: int) -> State:
    """The state ``value``, the ``index``-th (from 0) of the object at ``item``."""
    if isinstance(value, str):
        if not _is_label(value):
            check_label(value, f"{item}: states: state {index + 1}")
        return State(value)
    where = f"{item}: states: state {index + 1}"
    if isinstance(value, dict):
        for key in value:
            if key not in _STATE_KEYS:
                check_label(key, f"{where}: a key")
                raise _key_error(key, _STATE_KEYS, where, "a state")
        if isinstance(value, _Repeated):
            raise ObjectsError(f"{where}: {value.repeated}: the key is given twice")
        if "label" not in value:
            raise ObjectsError(f"{where}: label: missing (a state object is "
                               '{"label": "in", "relative": "bowl"})')
        label = check_label(value["label"], f"{where}: label") \
            if not _is_label(value["label"]) else value["label"]
        rel = value.get("relative")
        if rel is not None and not _is_label(rel):
            check_label(rel, f"{where}: relative")
        return State(label, rel)
    raise ObjectsError(f"{where}: expected a string or an object "
                       f'{{"label": "in", "relative": "bowl"}}, not {_what(value)}')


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
        return FoonSyntaxError(name, n, _around(line, exc.colno),
                               f"not valid JSON: {exc.msg}{where}")
    n = max(i for i, line in enumerate(lines, start=1) if line.strip())
    line = lines[n - 1].rstrip("\r")
    return FoonSyntaxError(name, n, _around(line, len(line)),
                           f"not valid JSON: {exc.msg} (the file ends before the JSON does)")


def _around(line: str, column: int) -> str:
    """At most :data:`~foonlogic.errors.QUOTE_LIMIT` characters of ``line`` around ``column``."""
    if len(line) <= QUOTE_LIMIT:
        return line
    start = max(0, min(column - 1 - QUOTE_LIMIT // 2, len(line) - QUOTE_LIMIT))
    end = start + QUOTE_LIMIT
    return ("…" if start else "") + line[start:end] + ("…" if end < len(line) else "")


def load_objects(source: os.PathLike | str) -> ObjectsFile:
    """Read a goal or kitchen file (or inline text) with its name and shape.

    ``source`` is a path; a string that names no file is parsed as the
    objects themselves when it is inline JSON (``{...}``, ``[...]``) or
    FOON text (it starts with an ``O`` line, or holds a line end); its
    name is then ``<inline>``.

    Raises
    ------
    FoonSyntaxError, ObjectsError
        See :func:`parse_objects`; an ObjectsError too for a path that is
        no file, or a file larger than :data:`MAX_FILE_BYTES`.
    """
    text, name = _text_of(source)
    return parse_objects_file(text, name)


def read_objects(source: os.PathLike | str) -> list[KitchenItem]:
    """Read the objects of a goal or kitchen file (or inline text).

    ``source`` is a path; a string that names no file is parsed as the
    objects themselves (inline JSON or FOON text; see :func:`load_objects`).

    Raises
    ------
    FoonSyntaxError, ObjectsError
        See :func:`parse_objects`.
    """
    return list(load_objects(source).items)


def read_goals(source: os.PathLike | str) -> tuple[list[KitchenItem], bool]:
    """The goals of a goal file and whether the file holds a list of them.

    A JSON list (or several FOON object blocks) is a list of goals, to
    be answered each in turn; a single object is one goal.

    Raises
    ------
    ObjectsError
        Also for an empty list: a goal file names at least one goal.
    """
    goals = load_objects(source)
    if not goals.items:
        raise ObjectsError(f"{goals.name}: holds no goal (an empty list); give at least one")
    return list(goals.items), goals.is_list


def _text_of(source: os.PathLike | str) -> tuple[str, str]:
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
    too_big = ObjectsError(f"{path}: more than a goal or kitchen file may hold "
                           f"({MAX_FILE_BYTES // 2**20} MiB)")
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
        raise FoonSyntaxError(name, n, shorten(line),
                              f"not UTF-8 text (byte 0x{raw[exc.start]:02x} at offset "
                              f"{exc.start}); save the file as UTF-8") from None


def _parse_blocks(text: str, name: str) -> tuple[list[Node], set[int]]:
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
                raise FoonSyntaxError(name, n, shorten(line), "an object file holds O and S "
                                                              "lines only, not motions")
            raise FoonSyntaxError(name, n, shorten(line),
                                  "expected an object line (O) or a state line (S)")
        if len(fields) < 2 or not fields[1]:
            raise FoonSyntaxError(name, n, shorten(line),
                                  f"a {kind} line needs a label after its tab")
        if kind == "O":
            close()
            current = [label(fields[1], n, line, "the object's label"), [], []]
            continue
        if current is None:
            raise FoonSyntaxError(name, n, shorten(line),
                                  "a state line (S) must follow an object line (O)")
        related = None
        for extra in fields[2:]:
            if not extra:
                continue
            if extra.startswith("{") and extra.endswith("}"):
                current[2].extend(label(p.strip(), n, line, "an ingredient")
                                  for p in extra[1:-1].split(",") if p.strip())
            elif extra.startswith("[") and extra.endswith("]"):
                related = extra[1:-1].strip() or None
                if related is not None:
                    related = label(related, n, line, "the related object")
            else:
                raise FoonSyntaxError(name, n, shorten(line),
                                      "expected {ingredients} or [related object] after the "
                                      f"state label, not '{shorten(extra)}'")
        current[1].append(State(label(fields[1], n, line, "the state's label"), related))
        if len(current[1]) > MAX_STATES or len(current[2]) > MAX_STATES:
            raise FoonSyntaxError(name, n, shorten(line),
                                  f"the object has more than {MAX_STATES:,} states or "
                                  "ingredients, the most one may have")
    close()
    if not objects:
        raise ObjectsError(f"{name}: no objects found")
    return objects, label_only

"""What loading FOON files did: files loaded, skipped units, failures.

The values :meth:`foonlogic.kb.KnowledgeBase.load_many` and
:meth:`~foonlogic.kb.KnowledgeBase.load_file_report` return (and
``foonlogic stats --json`` prints as ``"warnings"``); importable from
:mod:`foonlogic.kb` as before.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from .errors import FoonError

__all__ = ["LoadReport", "LoadFailure", "LoadWarning", "FileLoad"]


@dataclass(frozen=True)
class LoadFailure:
    """A file that did not load, with the error that stopped it."""

    path: str
    error: FoonError

    @property
    def line(self) -> int | None:
        return getattr(self.error, "line", None)


@dataclass(frozen=True)
class LoadWarning:
    """Something loading noted and went on past: a skipped unit, a file cut off.

    ``line`` is the line of the file it is about (``None``: the file as a
    whole, such as a folder entry that is not a regular file); ``skipped``
    says whether a unit was skipped.
    """

    path: str
    line: int | None
    message: str
    skipped: bool = False

    def __str__(self) -> str:
        where = f"{self.path}:{self.line}" if self.line else self.path
        return f"{where}: {self.message}"

    def to_json(self) -> dict:
        """``{"path", "line", "message"}``."""
        return {"path": self.path, "line": self.line, "message": self.message}

    @classmethod
    def from_json(cls, d: dict) -> LoadWarning:
        line = d.get("line")
        return cls(
            str(d["path"]),
            int(line) if line else None,
            str(d["message"]),
            str(d.get("code", "")).startswith(("skipped(", "json(skipped(")),
        )


@dataclass(frozen=True)
class FileLoad:
    """What loading one file did (:meth:`KnowledgeBase.load_file_report`).

    ``status`` is ``"loaded"`` (first time in this KB), ``"unchanged"``
    (loaded before with the same content: nothing was done) or
    ``"reloaded"`` (its content changed: its earlier units were replaced,
    ``removed_units`` of them retracted because no other file holds them).
    """

    path: str
    status: str
    new_units: int = 0
    removed_units: int = 0
    warnings: tuple[LoadWarning, ...] = ()


@dataclass
class LoadReport:
    """What a :meth:`KnowledgeBase.load_many` call did.

    ``files`` lists every file read without error (unchanged ones too);
    ``unchanged`` and ``reloaded`` name the files that had been loaded
    before, ``removed_units`` counts the units the reloaded ones no longer
    hold; ``warnings`` lists what loading noted (skipped units, files cut
    off, folder entries that are not regular files).
    """

    files: list[str] = field(default_factory=list)
    new_units: int = 0
    failures: list[LoadFailure] = field(default_factory=list)
    unchanged: list[str] = field(default_factory=list)
    reloaded: list[str] = field(default_factory=list)
    removed_units: int = 0
    warnings: list[LoadWarning] = field(default_factory=list)

    @property
    def skipped_units(self) -> int:
        """How many degenerate units were skipped (each has a warning)."""
        return sum(w.skipped for w in self.warnings)

    def add(self, load: FileLoad) -> None:
        """Count one file's :class:`FileLoad` in."""
        self.files.append(load.path)
        self.warnings.extend(load.warnings)
        self.new_units += load.new_units
        self.removed_units += load.removed_units
        if load.status == "unchanged":
            self.unchanged.append(load.path)
        elif load.status == "reloaded":
            self.reloaded.append(load.path)

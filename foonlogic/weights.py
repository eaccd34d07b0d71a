"""Robot profiles: the success rates with which a robot performs motions.

A profile (section 7.1 of the dissertation) gives a robot's success rate
per motion, optionally per motion *with an object* (pouring from a heavy
pot is harder), and a default for the motions it does not list.  Files
use the ``label<TAB>rate`` lines of FOON course material::

    # NAO, the small robot of section 7.4
    pick-and-place	0.9
    pour	0.85
    pour	squeezer	0.4
    cut	0.01
    *	0.5

A line with three fields is an override (motion, object, rate); ``*``
names the default; a rate of 0.01 says "cannot do it" (section 7.1.1).
A header row ``motion<TAB>rate<TAB>duration`` adds a column of seconds
per motion (``-`` for none), for schedules (:func:`unit_durations`,
:mod:`foonlogic.schedule`).
Profiles are registered in a knowledge base's store under a name, and
several coexist.  The rules that pick a unit's rate are in
``kb/core/weights.pl``.

Examples
--------
>>> kb = KnowledgeBase([EXAMPLES])
>>> load_profile(kb, ROBOTS / "nao.tsv")
'nao'
>>> [p.name for p in profiles(kb)]
['nao']
>>> kb.close()
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from .engine.base import NoSolution
from .errors import FoonPathError, FoonSyntaxError, PrologError, UnknownLabelError
from .kb import EXAMPLES, KnowledgeBase

__all__ = [
    "Profile",
    "ProfileEntry",
    "load_profile",
    "profiles",
    "drop_profile",
    "unit_rate",
    "unit_durations",
    "profile_path",
    "ROBOTS",
]

ROBOTS = EXAMPLES / "robots"
"""The folder of the robot profiles that ship with foonlogic (``nao.tsv``)."""


@dataclass(frozen=True)
class ProfileEntry:
    """One line of a profile: ``object`` is None for a motion's own rate;
    ``motion`` is ``"*"`` for the default."""

    motion: str
    object: str | None
    rate: float


@dataclass(frozen=True)
class Profile:
    """A robot profile registered in a knowledge base."""

    name: str
    source: str | None
    entries: tuple[ProfileEntry, ...]

    @property
    def default(self) -> float | None:
        """The rate of motions the profile does not list (None: not set)."""
        for e in self.entries:
            if e.motion == "*":
                return e.rate
        return None

    def rate(self, motion: str) -> float | None:
        """The profile's own rate for ``motion`` (overrides aside), or None."""
        for e in self.entries:
            if e.motion == motion.lower() and e.object is None:
                return e.rate
        return None


def profile_path(name_or_path: os.PathLike | str) -> Path:
    """The file a ``--robot`` value names: a path, or a bundled profile's name.

    Raises
    ------
    FoonPathError
        If it is neither an existing file nor a bundled profile.
    """
    path = Path(name_or_path)
    if path.is_file():
        return path
    bundled = ROBOTS / f"{name_or_path}.tsv"
    if bundled.is_file():
        return bundled
    known = ", ".join(sorted(p.stem for p in ROBOTS.glob("*.tsv")))
    raise FoonPathError(
        str(name_or_path),
        f"no such profile file or bundled profile: {name_or_path} (bundled: {known})",
    )


def load_profile(kb: KnowledgeBase, path: os.PathLike | str, name: str | None = None) -> str:
    """Register the profile file ``path`` in ``kb``'s store; return its name.

    ``name`` defaults to the file's name without its extension; a profile
    of that name is replaced.  ``path`` may also name a bundled profile
    (``"nao"``).

    Raises
    ------
    FoonSyntaxError
        For a malformed line (with the file, the line and what was expected).
    FoonPathError
        If the file does not exist.
    """
    file = profile_path(path)
    args = {"path": str(file.absolute())}
    if name is not None:
        args["profile"] = str(name)
    reply = kb.call("load_profile", **args)
    if "syntax_error" in reply:
        e = reply["syntax_error"]
        raise FoonSyntaxError(e["path"], int(e["line"]), e["text"], e["reason"])
    return reply["name"]


def profiles(kb: KnowledgeBase) -> list[Profile]:
    """The profiles registered in ``kb``, in the order they were loaded."""
    out = []
    for p in kb.call("profiles"):
        entries = tuple(
            ProfileEntry(e["motion"], e["object"], float(e["rate"])) for e in p["entries"]
        )
        out.append(Profile(p["name"], p["source"], entries))
    return out


def drop_profile(kb: KnowledgeBase, name: str) -> None:
    """Remove profile ``name`` from ``kb`` (nothing if it is not there)."""
    kb.call("drop_profile", profile=str(name))


def unit_rate(
    kb: KnowledgeBase, unit: int, robot: str | None = None, human: str | None = None
) -> tuple[float, float]:
    """The robot's and the human's success rate for ``unit``.

    ``robot`` None uses the FOON's weighted motion lines (else 1.0);
    ``human`` None gives the human 1.0.

    Raises
    ------
    UnknownLabelError
        For an unknown profile.
    KeyError
        If there is no such unit.
    """
    try:
        reply = kb.call("unit_rate", unit=int(unit), robot=robot, human=human)
    except NoSolution:
        raise KeyError(unit) from None
    except PrologError as exc:
        raise _profile_error(kb, exc) from exc
    return float(reply["rate"]), float(reply["human_rate"])


def unit_durations(
    kb: KnowledgeBase, units: list[int] | tuple[int, ...], profile: str | None = None
) -> list[float | None]:
    """How long the performer of ``profile`` takes for each unit, in seconds.

    The profile's ``duration`` column (a header row ``motion<TAB>rate<TAB>duration``;
    overrides, the motion's, then its default), else the FOON's own times of
    the unit (end minus start); ``profile`` None uses the FOON's times only.
    None where nothing says.  The rules are in ``kb/core/weights.pl``.

    Raises
    ------
    UnknownLabelError
        For an unknown profile.
    KeyError
        For a unit that does not exist.
    """
    try:
        reply = kb.call("unit_durations", units=[int(u) for u in units], profile=profile)
    except PrologError as exc:
        raise _profile_error(kb, exc) from exc
    return [None if d is None else float(d) for d in reply]


def _profile_error(kb: KnowledgeBase, exc: PrologError) -> Exception:
    if exc.type == "existence" and exc.data.get("kind") == "robot_profile":
        name = str(exc.data.get("what", ""))
        return UnknownLabelError(name, tuple(p.name for p in profiles(kb)), kind="robot profile")
    if exc.type == "existence" and exc.data.get("kind") == "foon_unit":
        return KeyError(exc.data.get("what"))
    return exc

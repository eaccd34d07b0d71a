"""Teams: several robots and humans on one plan (section 7.5.3 of the dissertation).

"Multiple robots can be used … for executing manipulations that they are
best suited for."  A :class:`Team` names performers, each a robot or a
human with a profile (the same format as every profile,
:mod:`foonlogic.weights`) and optionally a limit on the steps it takes.
:func:`team_retrieve` finds the task tree *and* the assignment of its
steps to performers that together maximise the success probability under
the limits: with no limits every step goes to its best performer; with a
human budget of M steps it is the M-human-steps rule of section 7.3 over
several robots.  The search runs in Prolog (``kb/execution/team.pl``, whose module
documentation states the problem and why each method is exact).

Team files are TOML or JSON::

    # team.toml
    [[performer]]
    name = "nao"
    profile = "nao"                 # a profile file (relative to this file) or a bundled name
    [[performer]]
    name = "arm"
    profile = "arm.tsv"
    max_steps = 4                   # at most 4 steps (default: no limit)
    [[performer]]
    name = "alice"
    kind = "human"                  # robot (default) or human
    max_steps = 2                   # a human budget: the M of section 7.3

or ``{"performers": [{"name": "nao", "profile": "nao"}, …]}``.  A robot
without a profile has the FOON's own weights (else 1.0), a human without
one 1.0.

Examples
--------
>>> kb = KnowledgeBase([EXAMPLES / "weighted" / "mashed_potato_fig7_3.txt"])
>>> kitchen = read_objects(EXAMPLES / "weighted" / "mashed_potato_kitchen.json")
>>> team = Team((Performer("nao", profile="nao"), Performer("helper", "human", max_steps=1)))
>>> plan = team_retrieve(kb, Node("potato", (State("mashed"),)), kitchen, team)
>>> [(s.motion, s.performer) for s in plan.tree.steps]
[('wash', 'nao'), ('boil', 'nao'), ('mash', 'helper')]
>>> round(plan.tree.success_probability, 4), plan.method
(0.68, 'budget')
>>> kb.close()
"""

from __future__ import annotations

import json
import os
import re
import sys
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from .errors import FoonError, FoonPathError, FoonSyntaxError
from .kb import EXAMPLES, KnowledgeBase  # noqa: F401 (EXAMPLES: doctest)
from .model import Node, State, TaskTree  # noqa: F401 (Node, State: doctest)
from .objects_io import KitchenItem, read_objects  # noqa: F401 (read_objects: doctest)

__all__ = [
    "KINDS",
    "Performer",
    "Team",
    "TeamPlan",
    "TeamError",
    "read_team",
    "simple_team",
    "register_team",
    "team_retrieve",
]

KINDS = ("robot", "human")
"""The kinds of performer."""

_NAME = re.compile(r"^[^\s].{0,63}$")


class TeamError(FoonError):
    """A team is malformed: no performers, a repeated name, a bad limit or kind."""


@dataclass(frozen=True)
class Performer:
    """One member of a team.

    ``profile`` is a profile file or a bundled profile's name (None: the
    FOON's weights for a robot, 1.0 for a human); ``max_steps`` the most
    steps it takes (None: no limit).
    """

    name: str
    kind: str = "robot"
    profile: str | None = None
    max_steps: int | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not _NAME.match(self.name):
            raise TeamError(
                f"a performer's name is a non-empty text of at most 64 characters "
                f"not starting with a space, not {self.name!r}"
            )
        if self.kind not in KINDS:
            raise TeamError(f"performer {self.name!r}: kind is robot or human, not {self.kind!r}")
        if self.max_steps is not None and (
            not isinstance(self.max_steps, int)
            or isinstance(self.max_steps, bool)
            or self.max_steps < 0
        ):
            raise TeamError(
                f"performer {self.name!r}: max_steps is a whole number, 0 or more, "
                f"not {self.max_steps!r}"
            )
        if self.profile is not None and not isinstance(self.profile, str):
            raise TeamError(
                f"performer {self.name!r}: profile is a file or a bundled profile's "
                f"name, not {self.profile!r}"
            )

    def to_json(self) -> dict:
        return {
            "name": self.name,
            "kind": self.kind,
            "profile": self.profile,
            "max_steps": self.max_steps,
        }

    def describe(self) -> str:
        bits = [
            self.kind,
            f"profile {Path(self.profile).name}"
            if self.profile
            else ("FOON weights" if self.kind == "robot" else "rate 1.0"),
        ]
        if self.max_steps is not None:
            bits.append(f"at most {self.max_steps} step(s)")
        return f"{self.name} ({', '.join(bits)})"


@dataclass(frozen=True)
class Team:
    """The performers of a team, in the order ties are broken (first wins)."""

    performers: tuple[Performer, ...]
    source: str | None = field(default=None, compare=False)

    def __post_init__(self) -> None:
        if not self.performers:
            raise TeamError("a team needs at least one performer")
        names = [p.name for p in self.performers]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise TeamError(f"performer names must differ: {', '.join(dup)} more than once")

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.performers)

    def performer(self, name: str) -> Performer:
        """The performer called ``name``."""
        for p in self.performers:
            if p.name == name:
                return p
        raise KeyError(name)

    def to_json(self) -> dict:
        return {"performers": [p.to_json() for p in self.performers]}

    def describe(self) -> str:
        return "team: " + "; ".join(p.describe() for p in self.performers)


@dataclass(frozen=True)
class TeamPlan:
    """A task tree with each step's performer, and every performer's rate per step.

    ``tree.steps[i].performer`` is a performer's name; ``rates[i]`` maps
    every name to its rate for that step; ``method`` is how the optimum
    was found (``best``, ``budget``, ``bound`` or ``enumeration``, see
    ``kb/execution/team.pl``).
    """

    tree: TaskTree
    team: Team
    rates: tuple[dict[str, float], ...] = ()
    method: str | None = None
    reason: str = ""

    @property
    def found(self) -> bool:
        return self.tree.found

    def to_json(self) -> dict:
        out = self.tree.to_json()
        out["method"] = "team"
        out["team"] = self.team.to_json()["performers"]
        out["team_method"] = self.method
        if not self.tree.found:
            out["reason"] = self.reason or self.tree.reason
        # each step (with its unit id) gets its performer's kind and every performer's rate;
        # the deprecated "units" copy of the steps gets the same, as it always had them
        for i, (step, rates) in enumerate(zip(self.tree.steps, self.rates, strict=True)):
            extra = {"kind": self.team.performer(step.performer).kind, "rates": dict(rates)}
            out["steps"][i].update(extra)
            out["units"][i].update(extra)
        return out


def read_team(path: os.PathLike | str) -> Team:
    """Read a team file: TOML (``.toml``), JSON (``.json``), else whichever it parses as.

    Profile paths are relative to the team file's folder (a bundled
    profile's name stays as it is).

    Raises
    ------
    FoonPathError
        If there is no such file.
    FoonSyntaxError
        For text that is not TOML/JSON (with the line).
    TeamError
        For a well-formed file that is not a team (naming the file).
    """
    path = Path(path)
    if not path.is_file():
        raise FoonPathError(str(path), f"no such team file: {path}")
    try:
        text = path.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError as exc:
        raise FoonSyntaxError(str(path), 1, "", f"not UTF-8 text ({exc.reason})") from None
    suffix = path.suffix.lower()
    as_json = suffix == ".json"
    if suffix not in (".json", ".toml"):
        try:
            json.loads(text)
            as_json = True
        except json.JSONDecodeError:
            as_json = False
    if as_json:
        try:
            data = json.loads(text)
        except json.JSONDecodeError as exc:
            raise FoonSyntaxError(
                str(path), exc.lineno, _line(text, exc.lineno), f"not valid JSON: {exc.msg}"
            ) from None
        rows = data.get("performers", data.get("performer")) if isinstance(data, dict) else data
    else:
        if sys.version_info >= (3, 11):
            import tomllib
        else:  # Python 3.10: the same parser, as a package
            import tomli as tomllib
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            m = re.search(r"line (\d+)", str(exc))
            line = int(m.group(1)) if m else 1
            raise FoonSyntaxError(
                str(path), line, _line(text, line), f"not valid TOML: {exc}"
            ) from None
        rows = data.get("performer", data.get("performers"))
    if not isinstance(rows, list) or not rows:
        raise TeamError(
            f"{path}: a team file lists performers ([[performer]] tables in TOML, "
            f'"performers": [...] in JSON)'
        )
    performers = []
    for i, row in enumerate(rows, start=1):
        if not isinstance(row, dict):
            raise TeamError(
                f"{path}: performer {i} is not a table of name, kind, profile, max_steps"
            )
        unknown = sorted(set(row) - {"name", "kind", "profile", "max_steps"})
        if unknown:
            raise TeamError(
                f"{path}: performer {i}: unknown key(s) {', '.join(unknown)} "
                f"(known: name, kind, profile, max_steps)"
            )
        if "name" not in row:
            raise TeamError(f"{path}: performer {i} has no name")
        profile = row.get("profile")
        if isinstance(profile, str) and not Path(profile).is_absolute():
            local = path.parent / profile
            if local.is_file() or os.sep in profile or profile.endswith(".tsv"):
                profile = str(local)
        try:
            performers.append(
                Performer(row["name"], row.get("kind", "robot"), profile, row.get("max_steps"))
            )
        except TeamError as exc:
            raise TeamError(f"{path}: {exc}") from None
    try:
        return Team(tuple(performers), str(path))
    except TeamError as exc:
        raise TeamError(f"{path}: {exc}") from None


def _line(text: str, n: int) -> str:
    lines = text.splitlines()
    return lines[n - 1] if 0 < n <= len(lines) else ""


def simple_team(
    robots: Sequence[str], human: str | None = None, human_steps: int | None = None
) -> Team:
    """The team of ``--robot A --robot B --human H --human-steps M``.

    Robots are named by their profiles' file names (``nao``, ``arm``;
    a repeated name gets ``-2``, ``-3``); the human, called ``human``,
    joins with the budget ``human_steps`` (None: no limit) when
    ``human`` is given or ``human_steps`` is.
    """
    performers = []
    seen: dict[str, int] = {}
    for r in robots:
        base = Path(r).stem or "robot"
        seen[base] = seen.get(base, 0) + 1
        name = base if seen[base] == 1 else f"{base}-{seen[base]}"
        performers.append(Performer(name, "robot", r))
    if human is not None or human_steps is not None:
        name = "human" if "human" not in seen else "human assistant"
        performers.append(Performer(name, "human", human, human_steps))
    return Team(tuple(performers))


def register_team(kb: KnowledgeBase, team: Team) -> list[dict]:
    """Load each performer's profile into ``kb`` (``team:<name>``); the team as Prolog wants it."""
    from .weights import load_profile

    out = []
    for p in team.performers:
        profile = load_profile(kb, p.profile, name=f"team:{p.name}") if p.profile else None
        out.append({"name": p.name, "kind": p.kind, "profile": profile, "max_steps": p.max_steps})
    return out


def team_retrieve(
    kb: KnowledgeBase,
    goal: KitchenItem | str,
    kitchen: Iterable[KitchenItem | str],
    team: Team,
    *,
    level: int = 3,
    timeout: float | None = 10.0,
    members: list[dict] | None = None,
) -> TeamPlan:
    """The most probable task tree and assignment of its steps to ``team``'s performers.

    Parameters
    ----------
    kb : KnowledgeBase
    goal, kitchen
        As for :func:`foonlogic.retrieval.retrieve`.
    team : Team
    level : int
        Hierarchy level (1, 2 or 3).
    timeout : float or None
        Seconds allowed for the search.
    members : list of dict, optional
        What :func:`register_team` returned for ``team`` and ``kb`` (the
        profiles are loaded once; by default they are loaded now).

    Returns
    -------
    TeamPlan
        ``tree.found`` False when no tree exists (``tree.missing_alternatives``
        say what the kitchen lacks) or no assignment meets the limits
        (``reason == "limits"``).

    Raises
    ------
    UnknownLabelError
        If no FOON object matches ``goal``.
    FoonPathError, FoonSyntaxError
        For a performer's profile that cannot be read.
    QueryLimitError
        If the search takes longer than ``timeout``.
    """
    from .tree_query import query, query_args, tree_from_json

    if members is None:
        members = register_team(kb, team)
    args = query_args(goal, list(kitchen), level, None, None, 0, timeout, "optimal")
    args["team"] = members
    reply = query(kb, "team_tree", args)
    tree = tree_from_json(reply)
    rates = tuple(
        {str(k): float(v) for k, v in (s.get("rates") or {}).items()} for s in reply["units"]
    )
    return TeamPlan(tree, team, rates, reply.get("team_method"), str(reply.get("reason") or ""))

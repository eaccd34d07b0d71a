"""Learning success rates from recorded runs (section 7.5.1 of the dissertation).

"Weights would have to be learned for each robot … by measuring the
frequency of successful manipulation trials" (sections 7.1.1, 7.5.1).
Every run of ``foonlogic execute``/``run`` records each attempt at each
step and its outcome (``docs/recordings.md``); this module reads those
attempts back with the rerun SDK (:func:`foonlogic.recordings.read_attempts`)
and turns them into a robot profile that retrieval uses like any other.

The model: each key (a motion, or a motion with an object label) has an
unknown success rate ``p``; every attempt of the performer at a step of
that key is a Bernoulli trial (``done`` a success, ``failed`` a failure;
``skipped`` attempts are no trials).  With a prior rate ``q`` (from a
prior profile) worth ``w`` pseudo-trials the prior is
``Beta(w q, w (1 - q))``; without one it is ``Beta(1, 1)`` (uniform).
After ``s`` successes and ``f`` failures the posterior is
``Beta(a + s, b + f)``; the learned rate is its mean
``(a + s) / (a + b + s + f)`` and the 90% credible interval its 5% and
95% quantiles.  The posterior is valid whatever made the runs stop or
retry (the likelihood of the attempts does not depend on the stopping
rule), so retried and aborted runs count as they are.

``by="motion+object"`` also learns ``motion<TAB>object<TAB>rate``
overrides: an attempt counts for its motion and for every object label
of its unit (inputs and outputs).  Labels that occur in every observed
unit of a motion tell nothing apart and get no override.  Retrieval
takes the *lowest* override among a unit's labels (``kb/core/weights.pl``),
so a label shared by easy and hard units of one motion gets the mixed
rate of both; the motion's own line is always written.

Examples
--------
>>> est = RateEstimate("pour", None, successes=45, failures=5)
>>> round(est.rate, 4), [round(x, 3) for x in est.interval()]
(0.8846, [0.805, 0.948])
>>> prior = RateEstimate("pour", None, 0, 0, prior_alpha=8.0, prior_beta=2.0)
>>> prior.rate
0.8
"""

from __future__ import annotations

import logging
import math
import os
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from .errors import FoonError, FoonPathError
from .model import Node, Step, TaskTree
from .output import open_output
from .recordings import AttemptLog, RecordingError, read_attempts
from .weights import Profile

__all__ = [
    "BY",
    "RateEstimate",
    "LearnedProfile",
    "LearnError",
    "recording_files",
    "count_attempts",
    "learn_profile",
    "simulate_runs",
    "max_error",
    "DEFAULT_PRIOR_WEIGHT",
]

log = logging.getLogger(__name__)

BY = ("motion", "motion+object")
"""What rates are learned for: each motion, or also each motion with an object label."""

DEFAULT_PRIOR_WEIGHT = 10.0
"""How many pseudo-trials a prior profile's rate is worth by default."""

_EPS = 1e-9


class LearnError(FoonError):
    """Learning cannot start: no recording to read, or a bad setting."""


@dataclass(frozen=True)
class RateEstimate:
    """The posterior of one success rate: counts and a Beta prior.

    ``object`` is None for a motion's own rate.
    """

    motion: str
    object: str | None
    successes: int
    failures: int
    prior_alpha: float = 1.0
    prior_beta: float = 1.0

    @property
    def attempts(self) -> int:
        """The trials counted (successes and failures)."""
        return self.successes + self.failures

    @property
    def alpha(self) -> float:
        """The posterior's first parameter."""
        return self.prior_alpha + self.successes

    @property
    def beta(self) -> float:
        """The posterior's second parameter."""
        return self.prior_beta + self.failures

    @property
    def rate(self) -> float:
        """The posterior mean: the learned success rate."""
        return self.alpha / (self.alpha + self.beta)

    def interval(self, level: float = 0.9) -> tuple[float, float]:
        """The equal-tailed credible interval of the posterior (90% by default)."""
        from scipy.stats import beta as beta_dist

        a, b = max(self.alpha, _EPS), max(self.beta, _EPS)
        lo, hi = beta_dist.ppf([(1 - level) / 2, (1 + level) / 2], a, b)
        return float(lo), float(hi)

    def to_json(self) -> dict:
        lo, hi = self.interval()
        return {
            "motion": self.motion,
            "object": self.object,
            "successes": self.successes,
            "failures": self.failures,
            "attempts": self.attempts,
            "prior": {"alpha": self.prior_alpha, "beta": self.prior_beta},
            "rate": self.rate,
            "ci90": [lo, hi],
        }


@dataclass(frozen=True)
class LearnedProfile:
    """A robot profile learned from recordings, with the evidence for each rate.

    Attributes
    ----------
    estimates : tuple of RateEstimate
        One per motion (and motion with object), sorted; entries of the
        prior profile that no attempt touched keep the prior's rate.
    default : float or None
        The prior profile's default rate (``*``), carried over.
    performer : str
        Whose attempts were counted (``"robot"``).
    by : str
        ``"motion"`` or ``"motion+object"``.
    recordings : tuple of str
        The files read.
    skipped : tuple of (str, str)
        Files that could not be read, with the reason.
    prior : str or None
        The prior profile's name.
    prior_weight : float
        Pseudo-trials per prior rate.
    """

    estimates: tuple[RateEstimate, ...]
    default: float | None = None
    performer: str = "robot"
    by: str = "motion"
    recordings: tuple[str, ...] = ()
    skipped: tuple[tuple[str, str], ...] = ()
    prior: str | None = None
    prior_weight: float = DEFAULT_PRIOR_WEIGHT

    def estimate(self, motion: str, object: str | None = None) -> RateEstimate | None:
        """The estimate of ``motion`` (with ``object``), or None."""
        key = (motion.lower(), None if object is None else object.lower())
        for e in self.estimates:
            if (e.motion, e.object) == key:
                return e
        return None

    def rates(self) -> dict[str, float]:
        """The learned rate of each motion (overrides aside)."""
        return {e.motion: e.rate for e in self.estimates if e.object is None}

    def to_tsv(self) -> str:
        """The profile file (``docs/formats.md``): loadable with ``--robot``."""
        lines = [
            f"# learned by foonlogic learn from {len(self.recordings)} recording(s): "
            f"{self.performer}'s attempts, by {self.by}",
            "# rate = posterior mean of Beta(prior + successes, prior + failures)"
            + (
                f"; prior {self.prior} worth {self.prior_weight:g} trials"
                if self.prior
                else "; prior Beta(1, 1)"
            ),
            "# each rate follows a comment: successes/attempts, 90% credible interval",
        ]
        for e in self.estimates:
            lo, hi = e.interval()
            key = e.motion if e.object is None else f"{e.motion}\t{e.object}"
            what = e.motion if e.object is None else f"{e.motion} with {e.object}"
            lines.append(f"# {what}: {e.successes}/{e.attempts}, 90% [{lo:.3f}, {hi:.3f}]")
            lines.append(f"{key}\t{e.rate:.4f}")
        if self.default is not None:
            lines.append("# the prior's default")
            lines.append(f"*\t{self.default:.4f}")
        return "\n".join(lines) + "\n"

    def write(self, path: os.PathLike | str) -> None:
        """Write :meth:`to_tsv` to ``path`` by the rules of :mod:`foonlogic.output`.

        A regular file is replaced whole (atomically, keeping its mode),
        ``-`` is standard output, a device or FIFO is written directly.
        """
        with open_output(path) as out:
            out.write(self.to_tsv())

    def to_json(self) -> dict:
        return {
            "performer": self.performer,
            "by": self.by,
            "prior": self.prior,
            "prior_weight": self.prior_weight,
            "default": self.default,
            "recordings": len(self.recordings),
            "attempts": sum(e.attempts for e in self.estimates if e.object is None),
            "skipped": [{"path": p, "reason": r} for p, r in self.skipped],
            "rates": [e.to_json() for e in self.estimates],
        }


def recording_files(paths: Iterable[os.PathLike | str]) -> list[Path]:
    """The recordings ``paths`` name: files as they are, a folder's ``*.rrd`` files, sorted.

    Raises
    ------
    FoonPathError
        For a path that does not exist.
    """
    out: list[Path] = []
    for p in paths:
        p = Path(p)
        if p.is_dir():
            out.extend(sorted(p.glob("*.rrd")))
        elif p.exists():
            out.append(p)
        else:
            raise FoonPathError(str(p), f"no such recording or folder: {p}")
    return out


Key = tuple[str, "str | None"]


def _step_labels(step: Step) -> list[str]:
    seen: dict[str, None] = {}
    for node in (*step.inputs, *step.outputs):
        seen.setdefault(node.label.lower(), None)
    return list(seen)


def count_attempts(
    logs: Iterable[AttemptLog], *, by: str = "motion", performer: str = "robot"
) -> dict[Key, list[int]]:
    """Successes and failures of ``performer`` per key, over ``logs``.

    Keys are ``(motion, None)`` and, with ``by="motion+object"``, also
    ``(motion, label)`` for the object labels that tell units of a
    motion apart (see the module documentation).  Values are
    ``[successes, failures]``.
    """
    if by not in BY:
        raise ValueError(f"by is one of {', '.join(BY)}, not {by!r}")
    counts: dict[Key, list[int]] = {}
    label_units: dict[str, dict[str, set]] = {}  # motion -> label -> units seen with it
    motion_units: dict[str, set] = {}
    for entry in logs:
        for a in entry.attempts:
            if a.performer != performer or a.outcome not in ("done", "failed"):
                continue
            step = entry.steps[a.step - 1]
            motion = step.motion.lower()
            hit = 0 if a.outcome == "done" else 1
            counts.setdefault((motion, None), [0, 0])[hit] += 1
            if by == "motion+object":
                unit_id = (step.motion, step.inputs, step.outputs)
                motion_units.setdefault(motion, set()).add(unit_id)
                for label in _step_labels(step):
                    counts.setdefault((motion, label), [0, 0])[hit] += 1
                    label_units.setdefault(motion, {}).setdefault(label, set()).add(unit_id)
    if by == "motion+object":
        for motion, labels in label_units.items():
            for label, units in labels.items():
                if units == motion_units[motion]:
                    del counts[(motion, label)]
    return counts


def _prior_of(
    prior: Profile | None, weight: float, motion: str, label: str | None
) -> tuple[float, float]:
    if prior is None:
        return 1.0, 1.0
    rate = None
    if label is not None:
        rate = next(
            (e.rate for e in prior.entries if e.motion == motion and e.object == label), None
        )
    if rate is None:
        rate = prior.rate(motion)
    if rate is None:
        rate = prior.default
    if rate is None:
        return 1.0, 1.0
    return weight * rate, weight * (1.0 - rate)


def learn_profile(
    recordings: Iterable[os.PathLike | str | AttemptLog],
    *,
    prior: Profile | None = None,
    prior_weight: float = DEFAULT_PRIOR_WEIGHT,
    by: str = "motion",
    performer: str = "robot",
    strict: bool = False,
    progress: Callable[[], None] | None = None,
) -> LearnedProfile:
    """Learn a profile of ``performer``'s success rates from run recordings.

    Parameters
    ----------
    recordings : iterable
        ``.rrd`` paths (or :class:`~foonlogic.recordings.AttemptLog` values).
    prior : Profile, optional
        A profile (:func:`foonlogic.weights.profiles`) whose rates are the
        prior; its entries no attempt touched are kept as they are.
    prior_weight : float
        How many trials a prior rate is worth (more than 0).
    by : str
        ``"motion"`` or ``"motion+object"``.
    performer : str
        Whose attempts count (``"robot"``, or ``"human"`` to learn a human profile).
    strict : bool
        Raise on a file that cannot be read instead of warning and skipping it.
    progress : callable, optional
        Called once per recording read.

    Returns
    -------
    LearnedProfile

    Raises
    ------
    RecordingError, FoonPathError
        With ``strict``, for an unreadable file.
    ValueError
        For a bad ``by`` or ``prior_weight``.
    """
    if by not in BY:
        raise ValueError(f"by is one of {', '.join(BY)}, not {by!r}")
    if not prior_weight > 0:
        raise ValueError(
            f"the prior's weight is a number of trials more than 0, not {prior_weight!r}"
        )
    read: list[str] = []
    skipped: list[tuple[str, str]] = []

    def logs() -> Iterator[AttemptLog]:
        for r in recordings:
            try:
                entry = r if isinstance(r, AttemptLog) else read_attempts(r)
            except (RecordingError, FoonPathError) as exc:
                if strict:
                    raise
                log.warning("skipped %s", exc)
                skipped.append((str(r), str(exc)))
                entry = None
            if progress is not None:
                progress()
            if entry is not None:
                read.append(entry.path)
                yield entry

    counts = count_attempts(logs(), by=by, performer=performer)
    keys = set(counts)
    if prior is not None:
        for e in prior.entries:
            if e.motion != "*":
                keys.add((e.motion, e.object))
    estimates = []
    for motion, label in sorted(keys, key=lambda k: (k[0], k[1] or "")):
        s, f = counts.get((motion, label), (0, 0))
        a, b = _prior_of(prior, prior_weight, motion, label)
        estimates.append(RateEstimate(motion, label, s, f, a, b))
    return LearnedProfile(
        tuple(estimates),
        prior.default if prior is not None else None,
        performer,
        by,
        tuple(read),
        tuple(skipped),
        prior.name if prior is not None else None,
        float(prior_weight),
    )


def simulate_runs(
    trees: Sequence[TaskTree],
    kitchen: Iterable[Node],
    true_rate: Mapping[int, float] | Callable[[Step], float],
    runs: int,
    folder: os.PathLike | str,
    *,
    seed: int = 0,
    retries: int = 20,
    policy: str = "retry",
) -> list[Path]:
    """Execute ``runs`` simulated runs whose robot succeeds at hidden true rates; record each.

    Run ``i`` executes ``trees[i % len(trees)]`` (round robin, so that
    every tree's motions get tried) with a
    :class:`~foonlogic.execution.SimulatedRobot` seeded ``seed + i``
    drawing against ``true_rate`` (a unit → rate mapping or a function of
    the step), not against the plan's rates, and writes
    ``folder/run-<i>.rrd``.  This is the loop of ``docs/learning.md``:
    a hidden profile makes recordings, :func:`learn_profile` recovers it.

    Returns
    -------
    list of Path
        The recordings written, in run order.
    """
    from .execution import SimulatedRobot, execute, make_policy
    from .viz.rerun import file_recording

    if not trees:
        raise ValueError("simulate_runs needs at least one task tree")
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    kitchen = list(kitchen)
    out = []
    for i in range(runs):
        path = folder / f"run-{i:05d}.rrd"
        with file_recording(path) as rec:
            execute(
                trees[i % len(trees)],
                kitchen,
                robot=SimulatedRobot(seed + i, rates=true_rate),
                policy=make_policy(policy, retries),
                recording=rec,
                properties={"robot": "simulated", "seed": seed + i},
            )
        out.append(path)
    return out


def max_error(learned: LearnedProfile | Mapping[str, float], truth: Mapping[str, float]) -> float:
    """The largest absolute difference between learned and true motion rates (over ``truth``'s)."""
    rates = learned.rates() if isinstance(learned, LearnedProfile) else learned
    missing = [m for m in truth if m not in rates]
    if missing:
        return math.inf
    return max(abs(rates[m] - r) for m, r in truth.items())

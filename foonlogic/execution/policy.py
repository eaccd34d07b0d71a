"""What to do when a step fails: retry, hand over to the human, or abort.

The NAO experiments of the dissertation (section 7.4.2) had no notion of
failure: a failed primitive ruined the whole run.  A failure policy
decides after every failed attempt; the runner logs each
:class:`Decision` (to the Python log, the report and the recording).

``retry``  the same performer tries again, up to ``retries`` more times, then the run aborts.
``human``  the robot tries up to ``retries`` more times, then the step goes to the human
           (who also gets ``retries`` more tries before the run aborts).
``abort``  the first failure ends the run.

Examples
--------
>>> from foonlogic.model import Step
>>> step = Step(4, "pour", (), (), 0.3)
>>> policy = make_policy("human", retries=1)
>>> policy.decide(step, "robot", 1).action
'retry'
>>> d = policy.decide(step, "robot", 2)
>>> d.action, d.to
('handover', 'human')
>>> make_policy("abort").decide(step, "robot", 1).action
'abort'
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

from ..model import Step

__all__ = [
    "POLICIES",
    "ACTIONS",
    "Decision",
    "FailurePolicy",
    "RetryPolicy",
    "HandOverPolicy",
    "AbortPolicy",
    "make_policy",
]

POLICIES = ("retry", "human", "abort")
"""The names :func:`make_policy` knows."""

ACTIONS = ("retry", "handover", "abort")
"""What a :class:`Decision` may say."""


@dataclass(frozen=True)
class Decision:
    """A policy's answer to one failed attempt.

    Parameters
    ----------
    action : str
        One of :data:`ACTIONS`.
    reason : str
        Why, in words.
    to : str or None
        The performer who takes the step over (for ``handover``).
    step : int
        The step's position in the plan, from 1 (filled in by the runner).
    performer : str
        Who failed.
    attempt : int
        Which of that performer's attempts failed, from 1.
    """

    action: str
    reason: str
    to: str | None = None
    step: int = 0
    performer: str = ""
    attempt: int = 0

    def to_json(self) -> dict:
        return {
            "step": self.step,
            "performer": self.performer,
            "attempt": self.attempt,
            "action": self.action,
            "to": self.to,
            "reason": self.reason,
        }

    @classmethod
    def from_json(cls, d: dict) -> Decision:
        return cls(
            d["action"],
            d.get("reason", ""),
            d.get("to"),
            int(d.get("step", 0)),
            d.get("performer", ""),
            int(d.get("attempt", 0)),
        )


@runtime_checkable
class FailurePolicy(Protocol):
    """Decides what happens after a failed attempt."""

    # Read-only, so that the frozen dataclasses below are policies.
    @property
    def name(self) -> str: ...
    @property
    def retries(self) -> int: ...

    def decide(self, step: Step, performer: str, attempt: int) -> Decision:
        """The decision after ``performer``'s ``attempt``-th try at ``step`` failed."""
        ...


def _check_retries(retries: int) -> int:
    if isinstance(retries, bool) or not isinstance(retries, int) or retries < 0:
        raise ValueError(f"retries must be a non-negative integer, not {retries!r}")
    return retries


def _tries(attempt: int) -> str:
    return "1 attempt" if attempt == 1 else f"{attempt} attempts"


def _abort(step: Step, performer: str, attempt: int) -> Decision:
    return Decision(
        "abort",
        f"{performer} failed {step.motion} after {_tries(attempt)}",
        performer=performer,
        attempt=attempt,
    )


class _Retrying:
    """What the policies that first retry share: a checked ``retries`` and the retry decision."""

    retries: int

    def __post_init__(self) -> None:
        _check_retries(self.retries)

    def _retry(self, performer: str, attempt: int) -> Decision | None:
        """A retry while retries are left, else None."""
        if attempt <= self.retries:
            return Decision(
                "retry", f"retry {attempt} of {self.retries}", performer=performer, attempt=attempt
            )
        return None


@dataclass(frozen=True)
class RetryPolicy(_Retrying):
    """Retry with the same performer up to ``retries`` times, then abort."""

    retries: int = 2
    name: str = "retry"

    def decide(self, step: Step, performer: str, attempt: int) -> Decision:
        return self._retry(performer, attempt) or _abort(step, performer, attempt)


@dataclass(frozen=True)
class HandOverPolicy(_Retrying):
    """Retry up to ``retries`` times, then hand the step to ``to``; abort if ``to`` fails too."""

    retries: int = 0
    to: str = "human"
    name: str = "human"

    def decide(self, step: Step, performer: str, attempt: int) -> Decision:
        retry = self._retry(performer, attempt)
        if retry is not None:
            return retry
        if performer != self.to:
            return Decision(
                "handover",
                f"{performer} failed {step.motion} after {_tries(attempt)}; "
                f"handing it to the {self.to}",
                to=self.to,
                performer=performer,
                attempt=attempt,
            )
        return _abort(step, performer, attempt)


@dataclass(frozen=True)
class AbortPolicy:
    """Abort the run at the first failure."""

    retries: int = 0
    name: str = "abort"

    def decide(self, step: Step, performer: str, attempt: int) -> Decision:
        return Decision(
            "abort",
            f"{performer} failed {step.motion}; the policy is to abort",
            performer=performer,
            attempt=attempt,
        )


def make_policy(name: str, retries: int = 1, *, to: str = "human") -> FailurePolicy:
    """The failure policy called ``name`` (one of :data:`POLICIES`).

    Parameters
    ----------
    name : str
        ``retry``, ``human`` or ``abort``.
    retries : int
        How many more times a performer tries a failed step (ignored by ``abort``).
    to : str
        Who takes a step over under the ``human`` policy.

    Raises
    ------
    ValueError
        For an unknown name or a negative ``retries``.
    """
    _check_retries(retries)
    if name == "retry":
        return RetryPolicy(retries)
    if name == "human":
        return HandOverPolicy(retries, to)
    if name == "abort":
        return AbortPolicy()
    raise ValueError(f"a failure policy is one of {', '.join(POLICIES)}, not {name!r}")

"""Who performs a step: the executor protocol and the executors provided.

An executor stands for one performer (``"robot"`` or ``"human"``).  The
runner hands it an :class:`Instruction` (the step, the attempt, the
objects before and after) and gets back one of the :data:`OUTCOMES`.
A real robot plugs in as another class with the same two methods.

Provided: :class:`SimulatedRobot` (each step succeeds with the step's
success rate, drawn from a seeded generator, so runs repeat),
:class:`ScriptedHuman` (succeeds always, with a given rate, with the
plan's rate for the human of each step, or as scripted) and
:class:`InteractiveHuman` (asks a person at a terminal).

Examples
--------
>>> from foonlogic.model import Node, Step
>>> step = Step(1, "pour", (Node("water", ()),), (Node("pot", ()),), 0.5)
>>> def outcomes(seed):
...     robot = SimulatedRobot(seed)
...     return [robot.perform(Instruction(step, 1, 1, "robot", 1)) for _ in range(20)]
>>> outcomes(7) == outcomes(7), set(outcomes(7)) == {"done", "failed"}
(True, True)
>>> ScriptedHuman().perform(Instruction(step, 1, 1, "human", 1))
'done'
>>> planned = Step(2, "cut", (), (), 0.0, "human", robot_rate=0.9)
>>> ScriptedHuman(None, 0).perform(Instruction(planned, 1, 1, "human", 1))
'failed'
"""

from __future__ import annotations

import logging
import sys
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from typing import IO, Protocol, runtime_checkable

import numpy as np

from ..errors import FoonError, shorten
from ..model import Node, Step

__all__ = [
    "OUTCOMES",
    "Instruction",
    "Executor",
    "SimulatedRobot",
    "ScriptedHuman",
    "InteractiveHuman",
    "InteractionClosed",
    "robot_rate",
    "human_rate",
]

log = logging.getLogger(__name__)

OUTCOMES = ("done", "failed", "skipped")
"""What an executor may answer: the step was done, it failed, or it was skipped
(left undone on purpose: its outputs do not appear and no policy is asked)."""


class InteractionClosed(FoonError):
    """The person at the terminal can no longer answer (end of input)."""


@dataclass(frozen=True)
class Instruction:
    """What a performer is asked to do: one attempt at one step.

    Parameters
    ----------
    step : Step
        The step of the task tree.
    index : int
        Its position in the plan, from 1.
    total : int
        The number of steps in the plan.
    performer : str
        Who is asked (``"robot"`` or ``"human"``).
    attempt : int
        This performer's attempt at the step, from 1.
    """

    step: Step
    index: int
    total: int
    performer: str
    attempt: int

    @property
    def active(self) -> tuple[str, ...]:
        """Labels of the inputs that move in this step (``step.active``), sorted;
        empty when the annotation does not say."""
        return tuple(sorted({n.label for n in self.step.moving_inputs}))

    @property
    def before(self) -> tuple[Node, ...]:
        """The objects as they must be before the step (its inputs)."""
        return self.step.inputs

    @property
    def after(self) -> tuple[Node, ...]:
        """The objects as they will be after the step (its outputs)."""
        return self.step.outputs

    def text(self) -> str:
        """The instruction in words, several lines, as shown to a person."""
        head = f"step {self.index} of {self.total}: {self.step.motion}"
        if self.attempt > 1:
            head += f" (attempt {self.attempt})"
        lines = [head]
        for title, nodes in (("before", self.before), ("after", self.after)):
            lines.append(f"  {title}:")
            for node in nodes:
                mark = "  (moves)" if title == "before" and node in self.step.active else ""
                lines.append(f"    - {node}{mark}")
        return "\n".join(lines)

    def line(self) -> str:
        """The instruction on one line, for logs."""
        ins = ", ".join(str(n) for n in self.before)
        outs = ", ".join(str(n) for n in self.after)
        return f"{self.step.motion}: {ins} -> {outs}"


@runtime_checkable
class Executor(Protocol):
    """A performer of steps.

    Attributes
    ----------
    performer : str
        Whom this executor stands for (``"robot"``, ``"human"``).
    """

    performer: str

    def probability(self, step: Step) -> float:
        """The chance this performer does ``step`` successfully, as planned."""
        ...

    def perform(self, instruction: Instruction) -> str:
        """Carry out one attempt; return one of :data:`OUTCOMES`."""
        ...


def _rng(seed: int | np.random.Generator | None) -> np.random.Generator:
    return np.random.default_rng(seed)


def _draw(rng: np.random.Generator, rate: float) -> str:
    """One attempt that succeeds with probability ``rate`` (a rate of 1 draws nothing)."""
    if rate >= 1.0:
        return "done"
    return "done" if float(rng.random()) < rate else "failed"


def robot_rate(step: Step) -> float:
    """The robot's success rate for ``step``.

    A step planned for the human carries the robot's own rate in
    ``robot_rate`` (its ``success_rate`` is the human's); otherwise the
    step's ``success_rate`` is the robot's.
    """
    rate = getattr(step, "robot_rate", None)
    return float(step.success_rate if rate is None else rate)


def human_rate(step: Step) -> float:
    """The human's success rate for ``step``, as the plan gives it.

    ``step.human_rate`` when the plan says (retrieval fills it from the
    human profile, 1.0 without one); else the step's ``success_rate``
    for a step planned for the human; else 1.0 (the dissertation's
    human, who always succeeds).
    """
    rate = getattr(step, "human_rate", None)
    if rate is not None:
        return float(rate)
    return float(step.success_rate) if step.performer == "human" else 1.0


class SimulatedRobot:
    """A simulated robot: a step succeeds with the robot's success rate for it.

    Each attempt draws one number from the generator, so the same seed
    gives the same outcomes.  The rate is :func:`robot_rate` of the step,
    so a step handed from the human to the robot uses the robot's rate.

    Parameters
    ----------
    rng : int or numpy.random.Generator, optional
        The generator, or a seed for ``numpy.random.default_rng``.
    performer : str
        The name it performs under (``"robot"``).
    rates : mapping of int to float, or callable, optional
        The robot's *true* rates, when they differ from the plan's: a
        mapping from unit ids to rates (units it does not hold use the
        plan's rate) or a function of the :class:`~foonlogic.model.Step`.
        This is how a hidden profile drives simulated runs whose
        recordings ``foonlogic learn`` then reads (``docs/learning.md``);
        :meth:`probability` still answers the plan's rate.

    Examples
    --------
    >>> from foonlogic.model import Step
    >>> never = SimulatedRobot(0, rates={1: 0.0})
    >>> step = Step(1, "pour", (), (), 0.9)
    >>> never.probability(step), never.perform(Instruction(step, 1, 1, "robot", 1))
    (0.9, 'failed')
    """

    def __init__(
        self,
        rng: int | np.random.Generator | None = None,
        *,
        performer: str = "robot",
        rates: Mapping[int, float] | Callable[[Step], float] | None = None,
    ):
        self.rng = _rng(rng)
        self.performer = performer
        self.rates = rates

    def probability(self, step: Step) -> float:
        return robot_rate(step)

    def true_rate(self, step: Step) -> float:
        """The rate the simulation draws against: ``rates``' if given, else the plan's."""
        if self.rates is None:
            return robot_rate(step)
        if callable(self.rates):
            return float(self.rates(step))
        rate = self.rates.get(step.unit)
        return robot_rate(step) if rate is None else float(rate)

    def perform(self, instruction: Instruction) -> str:
        draw = float(self.rng.random())
        rate = self.true_rate(instruction.step)
        outcome = "done" if draw < rate else "failed"
        log.debug(
            "robot %s: draw %.4f against %.4f: %s", instruction.step.motion, draw, rate, outcome
        )
        return outcome


class ScriptedHuman:
    """A human assistant whose answers are known in advance.

    Scripted outcomes are given first, in order; after them each attempt
    succeeds with probability ``rate`` (always, by default, as in the
    dissertation's section 7.3), or, with ``rate=None``, with the rate
    the plan gives the human for the step (:func:`human_rate`: the human
    profile's rate that retrieval put in the step).

    Parameters
    ----------
    rate : float or None
        The chance of success once the script is used up, in [0, 1]; None
        for the plan's rate of each step.
    rng : int or numpy.random.Generator, optional
        The generator (or seed) for the draws when a rate is below 1.
    outcomes : iterable of str
        Outcomes to answer first, each one of :data:`OUTCOMES`.
    performer : str
        The name it performs under (``"human"``).

    Raises
    ------
    ValueError
        If ``rate`` is outside [0, 1] or an outcome is unknown.
    """

    def __init__(
        self,
        rate: float | None = 1.0,
        rng: int | np.random.Generator | None = None,
        *,
        outcomes: Iterable[str] = (),
        performer: str = "human",
    ):
        if rate is not None and not 0.0 <= rate <= 1.0:
            raise ValueError(f"a success rate is between 0 and 1, not {rate!r}")
        self.rate = None if rate is None else float(rate)
        self.rng = _rng(rng)
        self.script = list(outcomes)
        for outcome in self.script:
            if outcome not in OUTCOMES:
                raise ValueError(f"an outcome is one of {', '.join(OUTCOMES)}, not {outcome!r}")
        self.performer = performer

    def probability(self, step: Step) -> float:
        return human_rate(step) if self.rate is None else self.rate

    def perform(self, instruction: Instruction) -> str:
        if self.script:
            return self.script.pop(0)
        return _draw(self.rng, self.probability(instruction.step))


_ANSWERS = {
    "done": "done",
    "d": "done",
    "yes": "done",
    "y": "done",
    "failed": "failed",
    "fail": "failed",
    "f": "failed",
    "no": "failed",
    "n": "failed",
    "skip": "skipped",
    "skipped": "skipped",
    "s": "skipped",
}


class InteractiveHuman:
    """A person at a terminal: prints the instruction, asks how it went.

    The person answers ``done``, ``failed`` or ``skip`` (or ``d``/``f``/``s``);
    any other answer is refused and the question asked again, up to
    ``tries`` answers in all: an input that is not a terminal (a pipe, a
    file) gets :data:`PIPE_TRIES`, since what did not answer three times
    will not answer, and a terminal :data:`TERMINAL_TRIES`.  An answer is
    one line of at most :data:`MAX_ANSWER` characters (a longer one is read
    as several).

    Parameters
    ----------
    input : text stream, optional
        Where answers are read from (standard input by default).
    output : text stream, optional
        Where instructions and questions go (standard output by default).
    rate : float or None
        The chance of success used for planning figures; None for the
        plan's rate of each step (:func:`human_rate`).
    performer : str
        The name it performs under (``"human"``).
    tries : int, optional
        How many answers to read for one question (default: by the input,
        as above).

    Raises
    ------
    InteractionClosed
        From :meth:`perform`, when the input ends before an answer, or
        after ``tries`` answers none of which was one of the above.
    """

    prompt = "done / failed / skip? "
    PIPE_TRIES = 3
    TERMINAL_TRIES = 10
    MAX_ANSWER = 1000

    def __init__(
        self,
        input: IO[str] | None = None,
        output: IO[str] | None = None,
        *,
        rate: float | None = 1.0,
        performer: str = "human",
        tries: int | None = None,
    ):
        self.input = input
        self.output = output
        self.rate = None if rate is None else float(rate)
        self.performer = performer
        if tries is not None and tries < 1:
            raise ValueError(f"tries must be 1 or more, not {tries!r}")
        self.tries = tries

    def probability(self, step: Step) -> float:
        return human_rate(step) if self.rate is None else self.rate

    def _tries(self, inp: IO[str]) -> tuple[int, bool]:
        """How many answers to read, and whether ``inp`` is a terminal."""
        try:
            terminal = bool(inp.isatty())
        except (AttributeError, OSError, ValueError):
            terminal = False
        if self.tries is not None:
            return self.tries, terminal
        return (self.TERMINAL_TRIES if terminal else self.PIPE_TRIES), terminal

    def perform(self, instruction: Instruction) -> str:
        out = self.output or sys.stdout
        inp = self.input or sys.stdin
        tries, terminal = self._tries(inp)
        step = f"step {instruction.index} ({instruction.step.motion})"
        print(f"\nPlease do {instruction.text()}", file=out)
        for _ in range(tries):
            print(self.prompt, end="", file=out, flush=True)
            answer = inp.readline(self.MAX_ANSWER)
            if answer == "":
                print("", file=out)
                raise InteractionClosed(f"no answer for {step}: input closed")
            outcome = _ANSWERS.get(answer.strip().lower())
            if outcome is not None:
                return outcome
            shown = shorten(answer.strip(), 60)
            print(f"please answer done, failed or skip (not {shown!r})", file=out)
        where = "" if terminal else " (the input is not a terminal)"
        raise InteractionClosed(
            f"no answer for {step} after {tries} tries{where}: the answers are done, failed or skip"
        )

"""The two searches behind :func:`foonlogic.schedule.schedule`, on step indices.

:func:`list_schedule` is list scheduling: the ready step with the longest
tail (critical path to the end) first, on the performer that ends it
soonest, in the first gap of that performer's lane that fits.
:func:`exact_schedule` is a branch and bound over step orders and
performers, bounded by the critical path of what is left, that beats a
given plan or proves it optimal (up to a node limit).  Both keep the
``fixed`` steps where they are and start nothing else before ``now``.

Their arguments are the plan as :func:`~foonlogic.schedule.schedule`
prepares it: ``n`` steps, ``preds``/``succ`` lists of 0-based indices,
``eligible[i]`` the performers of step ``i``, ``dur[i][p]`` its seconds
on ``p``, ``mindur[i]`` the least of them, ``tail[i]`` the critical path
from ``i`` to the end, ``fixed`` ``{i: (performer, start, end)}``.
"""

from __future__ import annotations

import heapq
from bisect import bisect_right
from collections.abc import Iterable

__all__ = ["Lanes", "list_schedule", "exact_schedule"]


class Lanes:
    """Each performer's busy intervals, sorted, for placing a step into the first gap that fits."""

    def __init__(self, performers: Iterable[str]):
        self.starts: dict[str, list[float]] = {p: [] for p in performers}
        self.ends: dict[str, list[float]] = {p: [] for p in performers}

    def fit(self, p: str, est: float, d: float) -> tuple[float, int]:
        starts, ends = self.starts[p], self.ends[p]
        m = len(ends)
        if not m or est >= ends[-1]:
            return est, m
        k = bisect_right(ends, est)
        t = est
        while k < m:
            if t + d <= starts[k]:
                return t, k
            if ends[k] > t:
                t = ends[k]
            k += 1
        return t, k

    def put(self, p: str, k: int, start: float, end: float) -> None:
        self.starts[p].insert(k, start)
        self.ends[p].insert(k, end)

    def block(self, p: str, start: float, end: float) -> None:
        """Mark ``[start, end)`` busy on ``p`` (a fixed step), in order."""
        k = bisect_right(self.starts[p], start)
        self.put(p, k, start, end)

    def take(self, p: str, k: int) -> None:
        del self.starts[p][k]
        del self.ends[p][k]


def list_schedule(n, preds, succ, eligible, dur, tail, fixed, now):
    """List scheduling: ``(start, end, who)``, three lists indexed by step."""
    lanes = Lanes({p for ps in eligible for p in ps})
    start, end, who = [0.0] * n, [0.0] * n, [""] * n
    for i, (p, s, f) in fixed.items():
        start[i], end[i], who[i] = s, f, p
        lanes.block(p, s, f)
    left = [sum(1 for q in preds[i] if q not in fixed) for i in range(n)]
    ready = [(-tail[i], i) for i in range(n) if i not in fixed and not left[i]]
    heapq.heapify(ready)
    while ready:
        _, i = heapq.heappop(ready)
        est = max((end[p] for p in preds[i]), default=now)
        est = max(est, now)
        best: tuple | None = None
        for rank, p in enumerate(eligible[i]):
            d = dur[i][p]
            s, k = lanes.fit(p, est, d)
            cand = (s + d, s, rank, p, k)
            if best is None or cand < best:
                best = cand
        assert best is not None  # eligible[i] is never empty (see schedule)
        f, s, _, p, k = best
        lanes.put(p, k, s, f)
        start[i], end[i], who[i] = s, f, p
        for j in succ[i]:
            if j in fixed:
                continue
            left[j] -= 1
            if not left[j]:
                heapq.heappush(ready, (-tail[j], j))
    return start, end, who


def exact_schedule(n, preds, succ, eligible, dur, mindur, tail, best, node_limit, fixed, now):
    """Branch and bound over step orders and performers; ``best`` (makespan, plan) to beat."""
    lanes = Lanes({p for ps in eligible for p in ps})
    start, end, who = [0.0] * n, [0.0] * n, [""] * n
    done = [False] * n
    for i, (p, s, f) in fixed.items():
        start[i], end[i], who[i], done[i] = s, f, p, True
        lanes.block(p, s, f)
    left = [sum(1 for q in preds[i] if not done[q]) for i in range(n)]
    state = {"best": best, "nodes": 0, "complete": True}

    def bound(span: float) -> float:
        head = [0.0] * n
        lb = span
        for i in range(n):  # plan order is a topological order
            if done[i]:
                continue
            head[i] = max(
                now,
                max((end[p] if done[p] else head[p] + mindur[p] for p in preds[i]), default=now),
            )
            lb = max(lb, head[i] + tail[i])
        return lb

    def dfs(count: int, span: float) -> None:
        if count == n:
            if span < state["best"][0] - 1e-12:
                state["best"] = (span, (list(start), list(end), list(who)))
            return
        state["nodes"] += 1
        if state["nodes"] > node_limit:
            state["complete"] = False
            return
        if bound(span) >= state["best"][0] - 1e-12:
            return
        ready = sorted((i for i in range(n) if not done[i] and not left[i]), key=lambda i: -tail[i])
        for i in ready:
            est = max(now, max((end[p] for p in preds[i]), default=now))
            for p in eligible[i]:
                d = dur[i][p]
                s, k = lanes.fit(p, est, d)
                lanes.put(p, k, s, s + d)
                start[i], end[i], who[i], done[i] = s, s + d, p, True
                for j in succ[i]:
                    left[j] -= 1
                dfs(count + 1, max(span, s + d))
                for j in succ[i]:
                    left[j] += 1
                done[i] = False
                lanes.take(p, k)
                if not state["complete"]:
                    return

    dfs(len(fixed), max((f for _, _, f in fixed.values()), default=0.0))
    return state["best"], state["complete"]

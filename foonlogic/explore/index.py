"""What the explorer reads from a knowledge base, indexed once per hierarchy level.

:class:`FoonIndex` asks the :class:`~foonlogic.kb.KnowledgeBase` for its
units at levels 1, 2 and 3 (the JSON schema of ``kb/core/writer.pl``, as the
JSON export writes them) and keeps, per level, every distinct object
with the units that make it and the units that use it.  Searches and
neighbourhoods are then answered from memory, without a Prolog query.

Examples
--------
>>> from foonlogic.kb import EXAMPLES
>>> kb = KnowledgeBase([EXAMPLES / "weighted" / "tea_fig7_1.txt"])
>>> index = FoonIndex(kb)
>>> [o["text"] for o in index.search("tea cup", level=1)]
['tea cup']
>>> from foonlogic.model import State
>>> hood = index.neighbourhood(Node("tea", (State("sweetened"), State("in", "tea cup"))), 3)
>>> [u["motion"] for u in hood["made_by"]], hood["used_by"]
(['stir'], [])
>>> foon_lines(Node("bowl", (State("contains"), State("on", "table")), ("egg", "salt")))
['O\\tbowl', 'S\\tcontains\\t{egg,salt}', 'S\\ton\\t[table]']
>>> kb.close()
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..kb import KnowledgeBase
from ..model import Node

__all__ = ["FoonIndex", "foon_lines", "object_json", "LEVELS"]

LEVELS = (1, 2, 3)


def foon_lines(node: Node) -> list[str]:
    """The object as FOON text writes it: its ``O`` line and ``S`` lines.

    Ingredients go on the ``contains`` state if there is one, else on the
    first state, as ``kb/core/writer.pl`` writes them.
    """
    lines = [f"O\t{node.label}"]
    carrier = None
    if node.ingredients:
        carrier = next(
            (s for s in node.states if s.label == "contains" and s.relative is None),
            node.states[0] if node.states else None,
        )
        if carrier is None:
            lines.append("S\tcontains\t{" + ",".join(node.ingredients) + "}")
    for s in node.states:
        line = f"S\t{s.label}"
        if s.relative is not None:
            line += f"\t[{s.relative}]"
        if s == carrier:
            line += "\t{" + ",".join(node.ingredients) + "}"
        lines.append(line)
    return lines


def object_json(node: Node, made_by: int = 0, used_by: int = 0) -> dict:
    """An object for the API: the canonical JSON, its text, its FOON lines and its degrees."""
    return {
        **node.to_json(),
        "text": str(node),
        "foon": foon_lines(node),
        "made_by": made_by,
        "used_by": used_by,
    }


@dataclass
class _Level:
    units: dict[int, dict] = field(default_factory=dict)
    made_by: dict[Node, list[int]] = field(default_factory=dict)
    used_by: dict[Node, list[int]] = field(default_factory=dict)
    objects: list[Node] = field(default_factory=list)
    search_keys: list[tuple[str, str]] = field(default_factory=list)


class FoonIndex:
    """The units and objects of ``kb`` at every level, for quick lookup.

    Build it after loading; it does not follow later loads.

    Parameters
    ----------
    kb : KnowledgeBase
    """

    def __init__(self, kb: KnowledgeBase):
        self.kb = kb
        self.sources = kb.sources()
        self.urls = {s["path"]: list(s.get("urls") or []) for s in self.sources}
        self.stats = {level: kb.stats(level).to_json() for level in LEVELS}
        self.levels: dict[int, _Level] = {}
        for level in LEVELS:
            lv = _Level()
            for d in kb.call("units", level=level):
                uid = int(d["id"])
                lv.units[uid] = d
                for role, table in (("inputs", lv.used_by), ("outputs", lv.made_by)):
                    for obj in d[role]:
                        key = Node.from_json(obj).at_level(level)
                        ids = table.setdefault(key, [])
                        if uid not in ids:
                            ids.append(uid)
            seen = dict.fromkeys([*lv.made_by, *lv.used_by])
            lv.objects = sorted(seen, key=lambda n: (n.label, str(n)))
            lv.search_keys = [(n.label.lower(), str(n).lower()) for n in lv.objects]
            self.levels[level] = lv
        self.all_units = self.levels[3].units

    # -- objects -------------------------------------------------------------

    def object_count(self, level: int) -> int:
        """How many distinct objects ``level`` has."""
        return len(self.levels[level].objects)

    def describe(self, node: Node, level: int) -> dict:
        """``node`` at ``level`` for the API (see :func:`object_json`)."""
        lv = self.levels[level]
        key = node.at_level(level)
        return object_json(key, len(lv.made_by.get(key, ())), len(lv.used_by.get(key, ())))

    def knows(self, node: Node, level: int) -> bool:
        """Whether some unit at ``level`` has ``node`` (cut to the level) as input or output."""
        key = node.at_level(level)
        lv = self.levels[level]
        return key in lv.made_by or key in lv.used_by

    def search(self, text: str, level: int = 3, limit: int = 50) -> list[dict]:
        """The objects whose text contains ``text`` (case-insensitive), best first.

        A label equal to ``text`` comes first, then labels starting with
        it, then labels containing it, then objects whose states or
        ingredients contain it; ties by label and text.  An empty
        ``text`` matches every object.
        """
        q = " ".join(text.lower().split())
        lv = self.levels[level]
        hits = []
        for node, (label, full) in zip(lv.objects, lv.search_keys, strict=True):
            if label == q:
                rank = 0
            elif label.startswith(q):
                rank = 1
            elif q in label:
                rank = 2
            elif q in full:
                rank = 3
            else:
                continue
            hits.append((rank, node))
        hits.sort(key=lambda h: h[0])  # stable: label order within a rank
        return [self.describe(node, level) for _, node in hits[:limit]]

    def count_matches(self, text: str, level: int = 3) -> int:
        """How many objects :meth:`search` would find without a limit."""
        q = " ".join(text.lower().split())
        return sum(1 for _, full in self.levels[level].search_keys if q in full)

    # -- units ---------------------------------------------------------------

    def unit(self, unit_id: int) -> dict | None:
        """A unit in the JSON export's schema, with ``source_urls`` per source; None if unknown."""
        d = self.all_units.get(int(unit_id))
        if d is None:
            return None
        return self._with_urls(d)

    def _with_urls(self, d: dict) -> dict:
        return {**d, "source_urls": {f: self.urls.get(f, []) for f in d.get("sources") or ()}}

    def neighbourhood(self, node: Node, level: int, limit: int | None = None) -> dict:
        """The units that make ``node`` and the units that use it, at ``level``.

        Returns ``{"object", "level", "made_by": [Unit], "used_by": [Unit],
        "made_by_total", "used_by_total", "graph": {"nodes", "edges"}}``;
        with ``limit`` only the first ``limit`` units of each side are given
        (the totals say how many there are).  The graph is bipartite,
        object nodes ``o…`` (``focus`` marks ``node``) and motion nodes
        ``u<id>``, edges input -> motion -> output.
        """
        lv = self.levels[level]
        key = node.at_level(level)
        made_ids, used_ids = lv.made_by.get(key, []), lv.used_by.get(key, [])
        made = [self._with_urls(lv.units[u]) for u in made_ids[:limit]]
        used = [self._with_urls(lv.units[u]) for u in used_ids[:limit]]
        units = {u["id"]: u for u in [*made, *used]}
        return {
            "object": self.describe(key, level),
            "level": level,
            "made_by": made,
            "used_by": used,
            "made_by_total": len(made_ids),
            "used_by_total": len(used_ids),
            "graph": self._graph(list(units.values()), key, level),
        }

    def _graph(self, units: list[dict], focus: Node, level: int) -> dict:
        lv = self.levels[level]
        ids: dict[Node, str] = {focus: "o1"}
        nodes = [{"id": "o1", "kind": "object", "focus": True, **self.describe(focus, level)}]
        edges = []

        def obj(d: dict) -> str:
            key = Node.from_json(d).at_level(level)
            if key not in ids:
                ids[key] = f"o{len(ids) + 1}"
                nodes.append(
                    {
                        "id": ids[key],
                        "kind": "object",
                        "focus": False,
                        **object_json(
                            key, len(lv.made_by.get(key, ())), len(lv.used_by.get(key, ()))
                        ),
                    }
                )
            return ids[key]

        for u in units:
            mid = f"u{u['id']}"
            nodes.append(
                {
                    "id": mid,
                    "kind": "motion",
                    "unit": u["id"],
                    "motion": u["motion"],
                    "text": f"{u['motion']} #{u['id']}",
                }
            )
            for d in u["inputs"]:
                edges.append({"source": obj(d), "target": mid})
            for d in u["outputs"]:
                edges.append({"source": mid, "target": obj(d)})
        return {"nodes": nodes, "edges": edges}

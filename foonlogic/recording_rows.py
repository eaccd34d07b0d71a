"""The rows of a run recording as the rerun SDK reads them: per entity path, data by component.

:func:`read_rows` turns a recording's chunks into plain rows (index columns
under ``@<timeline>``, ``@static`` for static data); :func:`one`,
:func:`many`, :func:`merged` and :func:`ordered` read values and rows out
of them.  :mod:`foonlogic.recordings` rebuilds a run from these rows.
"""

from __future__ import annotations

from typing import Any

__all__ = ["read_rows", "one", "many", "merged", "ordered"]


def read_rows(reader, store=None, content=None) -> dict[str, list[dict]]:
    """Every row of every chunk of ``store``, per entity path: data columns by component name.

    ``content`` (entity path filters) keeps only the chunks of those entities."""
    import pyarrow as pa

    rows: dict[str, list[dict]] = {}
    stream = reader.stream(store=store)
    if content is not None:
        stream = stream.filter(content=content)
    for chunk in stream:
        batch = chunk.to_record_batch()
        columns = []
        for i, fld in enumerate(batch.schema):
            meta = fld.metadata or {}
            kind = meta.get(b"rerun:kind", b"").decode()
            col = batch.column(i)
            if kind == "index":
                if pa.types.is_timestamp(col.type) or pa.types.is_duration(col.type):
                    col = col.cast(pa.int64())
                columns.append(
                    (
                        "@" + meta.get(b"rerun:index_name", fld.name.encode()).decode(),
                        col.to_pylist(),
                    )
                )
            elif kind == "data":
                name = meta.get(b"rerun:component", fld.name.encode()).decode()
                columns.append((name, col.to_pylist()))
        out = rows.setdefault(chunk.entity_path, [])
        for r in range(chunk.num_rows):
            row = {"@static": chunk.is_static}
            for name, values in columns:
                if values[r] is not None:
                    row[name] = values[r]
            out.append(row)
    return {path: _rejoined(entity_rows) for path, entity_rows in rows.items()}


def _rejoined(entity_rows: list[dict]) -> list[dict]:
    """One row per logged row: the parts of a row that chunks split apart, joined again.

    A row's components may come in several chunks (``rerun rrd optimize``
    puts a large text column in a chunk of its own); the parts of one
    ``log`` call share every index value (``@log_time`` is per call), so
    rows with the same index values are one row.  Static rows have no index
    and stay as they are."""
    joined: dict[tuple, dict] = {}
    out: list[dict] = []
    for row in entity_rows:
        if row.get("@static"):
            out.append(row)
            continue
        key = tuple(sorted((k, v) for k, v in row.items() if k.startswith("@")))
        if key in joined:
            joined[key].update(row)
        else:
            joined[key] = dict(row)
            out.append(joined[key])
    return out


def one(row: dict, name: str, default: Any = None) -> Any:
    """The one value of component ``name`` in ``row`` (its first), or ``default``."""
    value = row.get(name)
    if value is None or (isinstance(value, list) and not value):
        return default
    return value[0] if isinstance(value, list) else value


def many(row: dict, name: str) -> list:
    """Every value of component ``name`` in ``row`` (none: ``[]``)."""
    value = row.get(name)
    if value is None:
        return []
    return list(value) if isinstance(value, list) else [value]


def merged(rows: list[dict]) -> dict:
    """The static rows of an entity merged into one (components may come in several chunks)."""
    out: dict = {}
    for row in rows:
        if row.get("@static"):
            out.update(row)
    return out


def ordered(rows: list[dict]) -> list[dict]:
    """The temporal rows of an entity, in the order they were logged (step, then log time)."""
    temporal = [r for r in rows if not r.get("@static")]
    return sorted(temporal, key=lambda r: (r.get("@step", 0), r.get("@log_time", 0)))

"""The summary table: one row per case, as Parquet and CSV."""

from __future__ import annotations

import csv
import io
import os
from pathlib import Path

from .runner import SUMMARY_KEYS

BOOKKEEPING = ("case", "status", "message", "wall_s")


def columns(rows: list[dict], keys: list[str]) -> list[str]:
    """case, the varied keys as named in [vary], status, message, wall_s, the cycle-summary
    keys of the last revolution, then any further keys cosim reported (sorted)."""
    known = set(BOOKKEEPING) | set(SUMMARY_KEYS) | {"values", "sha256", "worker"}
    extra = sorted({k for row in rows for k in row} - known)
    return ["case", *keys, "status", "message", "wall_s", *SUMMARY_KEYS, *extra]


def flatten(rows: list[dict], keys: list[str]) -> list[dict]:
    names = columns(rows, keys)
    flat = []
    for row in rows:
        values = row.get("values", {})
        record = {name: row.get(name) for name in names}
        for key in keys:
            record[key] = values.get(key)
        flat.append(record)
    return flat


def table(rows: list[dict], keys: list[str]):
    import pyarrow as pa

    names = columns(rows, keys)
    flat = flatten(rows, keys)
    arrays = []
    for name in names:
        values = [record[name] for record in flat]
        if name == "revolution":
            kind = pa.int64()
        elif name in ("case", "status", "message"):
            kind = pa.string()
        elif name == "wall_s" or name in SUMMARY_KEYS:
            kind = pa.float64()
        else:
            kind = None  # the varied values and unknown keys: as they come
        if kind is None and all(isinstance(v, (int, float)) or v is None for v in values):
            if any(isinstance(v, float) for v in values):
                kind = pa.float64()
        arrays.append(pa.array(values, type=kind))
    return pa.Table.from_arrays(arrays, names=names)


def write(out_dir: Path, rows: list[dict], keys: list[str]) -> None:
    import pyarrow.parquet as pq

    out_dir.mkdir(parents=True, exist_ok=True)
    parquet = out_dir / "summary.parquet"
    partial = parquet.with_suffix(".parquet.partial")
    pq.write_table(table(rows, keys), partial)
    os.replace(partial, parquet)

    text = io.StringIO()
    writer = csv.DictWriter(text, fieldnames=columns(rows, keys), lineterminator="\n")
    writer.writeheader()
    for record in flatten(rows, keys):
        # repr keeps every digit of a float; None is an empty field.
        writer.writerow({k: ("" if v is None else repr(v) if isinstance(v, float) else v)
                         for k, v in record.items()})
    (out_dir / "summary.csv").write_text(text.getvalue())

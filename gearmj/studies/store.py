"""Study results on disk: a directory of Parquet files, one row per variant, written as variants finish.

Finished rows are written as small Parquet parts (``part-<n>.parquet``, written to a temporary name and
renamed, so a part is either whole or absent: a study killed at any moment leaves readable results).
At the end of a study the parts are merged into ``results.parquet``, sorted by plan order. Reading
takes every part, and where a variant appears twice (a part merged while the merge was interrupted)
keeps one row. A file is never changed once it has its name, so the store keeps the tables it wrote or read
(by path) and reads from disk only the files it has not seen: the merge does not read back this run's parts.
The schema metadata holds the unit of every column (``gearmj.units``, also on each
field as ``unit``), the plan (``gearmj.plan``) and the gearmj version; pandas, polars, DuckDB, Dask and
pyarrow read the directory as one table.
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from gearmj.errors import ModelError

MERGED = "results.parquet"
#: columns every study writes, before the factor and analysis columns
FIXED = {"index": "int", "variant": "str", "status": "str", "error": "str", "warnings": "strings",
         "library_warnings": "strings", "elapsed_s": "float"}


def _pyarrow():
    try:
        import pyarrow
        import pyarrow.parquet
    except ImportError:
        raise ModelError("study results need the 'pyarrow' package: pip install pyarrow.") from None
    return pyarrow


def arrow_type(kind: str):
    pa = _pyarrow()
    return {"int": pa.int64(), "str": pa.string(), "float": pa.float64(), "list": pa.list_(pa.float64()),
            "strings": pa.list_(pa.string()), "bool": pa.bool_()}[kind]


class ResultStore:
    """The results directory of one study: which variants are done, appending rows, merging, reading."""

    def __init__(self, path: str | Path | None, columns: dict[str, str], units: dict[str, str],
                 metadata: dict[str, Any]):
        """``columns``: name -> type ('int', 'str', 'float', 'list', 'strings', 'bool'), in order;
        ``units``: name -> unit; ``metadata``: stored as JSON in the schema (``gearmj.<key>``).
        Without a ``path`` the rows are kept in memory."""
        pa = _pyarrow()
        self.path = None if path is None else Path(path)
        self._memory: list = []
        self._seen: dict[Path, Any] = {}   # path -> its table (as stored: files are immutable once named)
        if self.path is not None and self.path.exists() and not self.path.is_dir():
            raise ModelError(f"study output {str(self.path)!r} is a file; give a directory for the results.")
        fields = [pa.field(name, arrow_type(kind), metadata={"unit": units.get(name, "")})
                  for name, kind in columns.items()]
        meta = {f"gearmj.{key}": json.dumps(value) for key, value in metadata.items()}
        meta["gearmj.units"] = json.dumps({name: units.get(name, "") for name in columns})
        self.schema = pa.schema(fields, metadata=meta)
        self._next = 1 + max((int(p.stem.split("-")[1]) for p in self.parts()), default=0)

    def parts(self) -> list[Path]:
        return sorted(self.path.glob("part-*.parquet")) if self.path is not None and self.path.is_dir() else []

    def files(self) -> list[Path]:
        if self.path is None:
            return []
        merged = self.path / MERGED
        return ([merged] if merged.exists() else []) + self.parts()

    def write(self, rows: list[dict[str, Any]]) -> None:
        """Write ``rows`` (dicts by column name; missing columns are null) as one new part, atomically."""
        if not rows:
            return
        pa = _pyarrow()
        table = pa.Table.from_pylist([{name: row.get(name) for name in self.schema.names} for row in rows],
                                     schema=self.schema)
        if self.path is None:
            self._memory.append(table)
            return
        self.path.mkdir(parents=True, exist_ok=True)
        target = self.path / f"part-{self._next:06d}.parquet"
        self._next += 1
        self._write(table, target)

    def _write(self, table, target: Path) -> None:
        _write_atomic(table, target)
        self._seen[target] = table

    def read(self):
        """Every stored row (one per variant id), as a pyarrow Table with this store's schema."""
        pa = _pyarrow()
        tables = list(self._memory)
        for path in self.files():
            if path not in self._seen:
                self._seen[path] = pa.parquet.read_table(path)
            table = self._seen[path]
            tables.append(table.select([n for n in self.schema.names if n in table.column_names]))
        if not tables:
            return self.schema.empty_table()
        table = pa.concat_tables([conform(t, self.schema) for t in tables])
        return unique_variants(table).replace_schema_metadata(self.schema.metadata)

    def merge(self, order: dict[str, int]) -> None:
        """Merge every part into ``results.parquet`` in plan ``order`` (variant id -> position); parts go."""
        pa = _pyarrow()
        parts = self.parts()
        if not parts:
            return
        table = self.read()
        ids = table.column("variant").to_pylist()
        positions = pa.array([order.get(i, len(order)) for i in ids])
        table = table.take(pa.compute.sort_indices(positions))
        self._write(table, self.path / MERGED)
        for path in parts:
            path.unlink()
            self._seen.pop(path, None)


def conform(table, schema):
    """``table`` with the columns of ``schema`` (absent ones null), cast to its types."""
    pa = _pyarrow()
    columns = [table.column(f.name).cast(f.type) if f.name in table.column_names else pa.nulls(len(table), f.type)
               for f in schema]
    return pa.Table.from_arrays(columns, schema=schema)


def unique_variants(table):
    """Keep the first row of each variant id."""
    pa = _pyarrow()
    ids = table.column("variant").to_pylist()
    first: dict[str, int] = {}
    for position, variant in enumerate(ids):
        first.setdefault(variant, position)
    if len(first) == len(ids):
        return table
    return table.take(pa.array(sorted(first.values())))


def _write_atomic(table, target: Path) -> None:
    pa = _pyarrow()
    temporary = target.with_name(f".{target.name}.{os.getpid()}.tmp")
    pa.parquet.write_table(table, temporary)
    os.replace(temporary, target)


def done_variants(table, retry_failed: bool = False) -> set[str]:
    """Variant ids already done (failed ones too, unless ``retry_failed``)."""
    ids = table.column("variant").to_pylist()
    if not retry_failed:
        return set(ids)
    return {i for i, status in zip(ids, table.column("status").to_pylist()) if status == "ok"}


def read_results(path: str | Path):
    """A study's results directory (or one Parquet file of it) as one pyarrow Table, one row per variant."""
    pa = _pyarrow()
    path = Path(path)
    if not path.exists():
        raise ModelError(f"study results {str(path)!r} do not exist.")
    files: Iterable[Path] = [path] if path.is_file() else ([path / MERGED] if (path / MERGED).exists() else []) + \
        sorted(path.glob("part-*.parquet"))
    tables = [pa.parquet.read_table(p) for p in files]
    if not tables:
        raise ModelError(f"study results {str(path)!r} hold no Parquet files.")
    return unique_variants(pa.concat_tables(tables, promote_options="default"))

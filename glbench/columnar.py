"""glbench's time-series format: Parquet files, one row per control tick, one typed
column per signal with its SI unit in the name, and the facts of the file (what it is,
how it was made) as JSON under the file metadata key ``glbench``.

Both the trial traces of ``glbench run --traces`` (:mod:`glbench.trials.trace`) and the
sensing datasets of ``glbench sensing dataset`` (:mod:`glbench.sensing.data`) are written
here, with the driver's signals under the same names (:data:`DRIVER_COLUMNS`), so an
estimator trained offline on one reads the other.

Why Parquet rather than HDF5: it is columnar and compressed (a 15 s trial at 1 kHz is
tens of kB a column), typed, carries key-value metadata, and is read as it is by the
tools researchers train with (pandas, polars, DuckDB, PyArrow, R, Julia) without an HDF5
library; the files are written without timestamps, so the same data gives the same
bytes.
"""

from __future__ import annotations

import io
import json
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from glbench.errors import GLBenchError

__all__ = [
    "DRIVER_COLUMNS",
    "META_KEY",
    "ColumnarError",
    "parquet_bytes",
    "read_parquet",
    "write_parquet",
]

META_KEY = b"glbench"
"""The file metadata key of the file's facts (JSON)."""
DRIVER_COLUMNS = ("t", "current_a", "encoder_rad", "velocity_rad_s")
"""What the driver reports per tick, as :class:`glbench.driver.types.DriverReading`
names it: time [s], motor current [A], encoder angle [rad], encoder speed [rad/s]."""


class ColumnarError(GLBenchError):
    """A file that is not one of glbench's Parquet files."""


def parquet_bytes(columns: Mapping[str, Any], meta: Mapping[str, Any]) -> bytes:
    """``columns`` (name → equal-length array or list) and ``meta`` as Parquet bytes."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    table = pa.table({k: np.asarray(v) if not isinstance(v, list) else v for k, v in columns.items()})
    table = table.replace_schema_metadata({META_KEY: json.dumps(dict(meta), sort_keys=True).encode()})
    buf = io.BytesIO()
    pq.write_table(table, buf, compression="zstd")
    return buf.getvalue()


def write_parquet(path: str | os.PathLike[str], columns: Mapping[str, Any], meta: Mapping[str, Any]) -> None:
    """Write ``columns`` and ``meta`` to ``path`` atomically (never a partial file)."""
    from glbench.io import write_atomic

    write_atomic(path, parquet_bytes(columns, meta))


def read_parquet(path: str | os.PathLike[str]) -> tuple[dict[str, NDArray[Any]], dict[str, Any]]:
    """A file written by :func:`write_parquet`: its columns (as numpy arrays) and facts.

    Raises:
        ColumnarError: naming the file, if it is missing, not Parquet, or has no facts.
    """
    import pyarrow as pa
    import pyarrow.parquet as pq

    try:
        table = pq.read_table(Path(path))
    except (OSError, pa.ArrowException) as exc:
        raise ColumnarError(f"{path}: not a glbench Parquet file ({exc})") from None
    raw = (table.schema.metadata or {}).get(META_KEY)
    if raw is None:
        raise ColumnarError(f"{path}: a Parquet file without glbench's facts (metadata key 'glbench')")
    try:
        meta = json.loads(raw)
    except json.JSONDecodeError:
        raise ColumnarError(f"{path}: its glbench facts are not JSON") from None
    return {name: table.column(name).to_numpy() for name in table.column_names}, meta

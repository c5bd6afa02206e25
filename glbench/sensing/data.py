"""The sensing dataset's format: grasp sequences as the driver reported them, with the
per-tick mode labels and per-sequence facts the simulator gave when it was generated
(``glbench sensing dataset``, :mod:`glbench.bench.dataset`). Training reads it here; the
estimator at run time never does.

On disk a dataset is one Parquet file of :mod:`glbench.columnar`, the format of the trial
traces (``glbench run --traces``): one row per tick, the driver's columns under the
traces' names (``t``, ``current_a``, ``encoder_rad``, ``velocity_rad_s``), then
``sequence`` (which sequence the tick is of, 0, 1, …) and ``label`` (0 parallel,
1 enveloping); the sequences' facts and how the set was made are its facts.
"""

from __future__ import annotations

import hashlib
import json
import pathlib
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from glbench.errors import ParameterError

__all__ = ["DATASET_FORMAT", "Dataset", "load_dataset"]

DATASET_FORMAT = 2
"""Format 2: Parquet (:mod:`glbench.columnar`), with the driver's speed; format 1 was
``.npz`` without it."""
PER_TICK = ("t", "current_a", "encoder_rad", "velocity_rad_s", "label")


@dataclass
class Dataset:
    """Sequences as flat arrays with offsets (sequence ``i`` is ``offsets[i]:offsets[i+1]``).

    Attributes:
        arrays: ``t``, ``current_a``, ``encoder_rad``, ``velocity_rad_s``, ``label`` (per
            tick, concatenated) and ``offsets``.
        sequences: per sequence: object, speed_rpm, seed, start_theta1_rad, gap_m,
            true_switch_theta1_rad.
        meta: how it was made (format, glbench version, fidelity, the plan's inputs).
    """

    arrays: dict[str, NDArray[Any]]
    sequences: list[dict[str, Any]]
    meta: dict[str, Any]

    def __len__(self) -> int:
        return len(self.sequences)

    def sequence(self, i: int) -> dict[str, NDArray[Any]]:
        """Sequence ``i``'s per-tick arrays."""
        a, b = int(self.arrays["offsets"][i]), int(self.arrays["offsets"][i + 1])
        return {k: v[a:b] for k, v in self.arrays.items() if k != "offsets"}

    def digest(self) -> str:
        """SHA-256 of the contents (arrays, sequence facts, the plan) — not of the file's
        bytes, which carry zip timestamps.
        """
        h = hashlib.sha256()
        for k in sorted(self.arrays):
            h.update(k.encode())
            h.update(np.ascontiguousarray(self.arrays[k]).tobytes())
        h.update(json.dumps(self.sequences, sort_keys=True).encode())
        h.update(json.dumps({k: v for k, v in self.meta.items() if k != "wall_s"}, sort_keys=True).encode())
        return h.hexdigest()

    def save(self, path: pathlib.Path) -> None:
        """Write to ``path`` (Parquet, atomically)."""
        from glbench.columnar import write_parquet

        offsets = self.arrays["offsets"]
        columns: dict[str, Any] = {k: self.arrays[k] for k in PER_TICK[:-1]}
        columns["sequence"] = np.repeat(np.arange(len(self), dtype=np.int32), np.diff(offsets))
        columns["label"] = self.arrays["label"]
        write_parquet(path, columns, {"sequences": self.sequences, "meta": self.meta})


def load_dataset(path: pathlib.Path) -> Dataset:
    """Read a dataset written by :meth:`Dataset.save`.

    Raises:
        ParameterError: if the file is missing, unreadable or of another format.
    """
    from glbench.columnar import ColumnarError, read_parquet

    try:
        columns, facts = read_parquet(path)
        meta, sequences = facts["meta"], facts["sequences"]
        arrays = {k: columns[k] for k in PER_TICK}
        counts = np.bincount(columns["sequence"], minlength=len(sequences))
    except ColumnarError as exc:
        raise ParameterError("dataset", f"not a glbench sensing dataset: {exc}") from None
    except (KeyError, TypeError, ValueError) as exc:
        raise ParameterError("dataset", f"{path}: not a glbench sensing dataset (no {exc})") from None
    if not isinstance(meta, dict) or meta.get("format") != DATASET_FORMAT:
        found = meta.get("format") if isinstance(meta, dict) else None
        raise ParameterError("dataset", f"{path}: format {found!r}, expected {DATASET_FORMAT}")
    arrays["offsets"] = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
    return Dataset(arrays, sequences, meta)

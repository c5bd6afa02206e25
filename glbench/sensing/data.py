"""The sensing dataset's format: grasp sequences as the driver reported them, with the
per-tick mode labels and per-sequence facts the simulator gave when it was generated
(``glbench sensing dataset``, :mod:`glbench.bench.dataset`). Training reads it here; the
estimator at run time never does.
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

DATASET_FORMAT = 1
PER_TICK = ("t", "current_a", "encoder_rad", "label")


@dataclass
class Dataset:
    """Sequences as flat arrays with offsets (sequence ``i`` is ``offsets[i]:offsets[i+1]``).

    Attributes:
        arrays: ``t``, ``current_a``, ``encoder_rad``, ``label`` (per tick, concatenated)
            and ``offsets``.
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
        """Write to ``path`` (``.npz``)."""
        header = json.dumps({"sequences": self.sequences, "meta": self.meta}, sort_keys=True)
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(".tmp.npz")
        np.savez(tmp, header=np.array(header), **self.arrays)  # type: ignore[arg-type]
        tmp.replace(path)


def load_dataset(path: pathlib.Path) -> Dataset:
    """Read a dataset written by :meth:`Dataset.save`.

    Raises:
        ParameterError: if the file is missing, unreadable or of another format.
    """
    try:
        with np.load(path, allow_pickle=False) as z:
            header = json.loads(str(z["header"]))
            arrays = {k: z[k] for k in (*PER_TICK, "offsets")}
    except (OSError, KeyError, ValueError) as exc:
        raise ParameterError("dataset", f"{path}: not a glbench sensing dataset ({exc})") from exc
    if header.get("meta", {}).get("format") != DATASET_FORMAT:
        raise ParameterError(
            "dataset", f"{path}: format {header.get('meta', {}).get('format')!r}, expected {DATASET_FORMAT}"
        )
    return Dataset(arrays, header["sequences"], header["meta"])

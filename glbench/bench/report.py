"""The run report: what ran (specs, entries, seeds), every trial, aggregates with counts
and spread, the machine and the wall time — validated against the committed JSON
Schema (``report.schema.json``) before it is written, and written atomically.

Everything but ``created_utc``, ``wall_s``, ``workers``, ``machine`` and the trials'
``wall_s`` is a function of the run's inputs: same suite and seed, same report.
"""

from __future__ import annotations

import functools
import json
import math
import os
import platform
import subprocess
import sys
from collections import Counter
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from glbench import __version__
from glbench.errors import GLBenchError

__all__ = [
    "SCHEMA_PATH",
    "VOLATILE_KEYS",
    "ReportError",
    "build_report",
    "load_report",
    "validate_report",
    "validate_trial_record",
    "write_report",
]

SCHEMA_PATH = Path(__file__).with_name("report.schema.json")
SCHEMA_ID = "glbench.report/1"
VOLATILE_KEYS = ("created_utc", "wall_s", "workers", "machine")
"""Top-level keys that may differ between two runs of the same inputs (with each trial's
``wall_s``)."""


class ReportError(GLBenchError):
    """A report that is unreadable or does not follow the schema."""


def _git_commit() -> str | None:
    from glbench.data import CHECKOUT, in_checkout

    if not in_checkout():
        return None  # an installed wheel: no repository to ask
    root = CHECKOUT
    try:
        out = subprocess.run(
            ["git", "rev-parse", "HEAD"], cwd=root, capture_output=True, text=True, timeout=10, check=True
        )
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip() or None


def _aggregate(records: list[dict[str, Any]]) -> list[dict[str, Any]]:
    groups: dict[str, list[dict[str, Any]]] = {}
    for r in records:
        key = json.dumps([r["task"], r["entry"], r["point"]], sort_keys=True)
        groups.setdefault(key, []).append(r)
    out = []
    for key in sorted(groups):
        rs = groups[key]
        outcomes = Counter(r["outcome"] for r in rs)
        figures: dict[str, dict[str, float | int]] = {}
        names = sorted({k for r in rs for k, v in r["figures"].items() if isinstance(v, (int, float))})
        for name in names:
            vals = [
                float(r["figures"][name])
                for r in rs
                if r["outcome"] not in ("error", "invalid_simulation")
                and isinstance(r["figures"].get(name), (int, float))
                and math.isfinite(float(r["figures"][name]))
            ]
            if not vals:
                continue
            mean = sum(vals) / len(vals)
            var = sum((v - mean) ** 2 for v in vals) / (len(vals) - 1) if len(vals) > 1 else 0.0
            figures[name] = {"n": len(vals), "mean": mean, "std": math.sqrt(var), "min": min(vals), "max": max(vals)}
        out.append(
            {
                "task": rs[0]["task"],
                "entry": rs[0]["entry"],
                "point": rs[0]["point"],
                "n": len(rs),
                "outcomes": dict(sorted(outcomes.items())),
                "success_rate": outcomes.get("success", 0) / len(rs),
                "figures": figures,
            }
        )
    return out


def build_report(run_info: dict[str, Any], records: list[dict[str, Any]], *, wall_s: float, workers: int) -> dict:
    """The report of a run from its description and its trial records (in id order)."""
    return {
        "schema": SCHEMA_ID,
        "glbench_version": __version__,
        "git_commit": _git_commit(),
        "created_utc": datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "wall_s": wall_s,
        "workers": workers,
        "machine": {"platform": platform.platform(), "python": sys.version.split()[0], "cpu_count": os.cpu_count()},
        "suite": run_info["suite"],
        "seed": run_info["seed"],
        "fidelity": run_info["fidelity"],
        "entries": run_info["entries"],
        "tasks": run_info["tasks"],
        "model_sha256": run_info.get("model_sha256"),
        "trials": records,
        "aggregates": _aggregate(records),
    }


def validate_trial_record(record: Any) -> str | None:
    """What is wrong with ``record`` as a trial of a report (a line of ``trials.jsonl``),
    by the schema's trial item; ``None`` if nothing.
    """
    import jsonschema

    schema = _schema()
    item = {**schema["properties"]["trials"]["items"], "$defs": schema.get("$defs", {})}
    error = jsonschema.exceptions.best_match(jsonschema.Draft202012Validator(item).iter_errors(record))
    if error is None:
        return None
    where = "/".join(str(p) for p in error.absolute_path)
    return f"{where}: {error.message}" if where else error.message


@functools.lru_cache(maxsize=1)
def _schema() -> dict[str, Any]:
    return dict(json.loads(SCHEMA_PATH.read_text()))


def validate_report(report: Any, source: str = "report") -> None:
    """Check ``report`` against the schema.

    Raises:
        ReportError: naming the first offending field.
    """
    import jsonschema

    try:
        jsonschema.validate(report, _schema(), cls=jsonschema.Draft202012Validator)
    except jsonschema.ValidationError as exc:
        where = "/".join(str(p) for p in exc.absolute_path) or "(top level)"
        raise ReportError(f"{source}: {where}: {exc.message}") from None


def write_report(path: str | os.PathLike[str], report: dict[str, Any]) -> None:
    """Validate ``report`` and write it atomically (never a partial or invalid file)."""
    from glbench.io import dumps_json, write_atomic

    text = dumps_json(report)
    validate_report(json.loads(text))
    write_atomic(path, text)


def load_report(path: str | os.PathLike[str]) -> dict[str, Any]:
    """Read and validate a report.

    Raises:
        ReportError: if it cannot be read, is not JSON, or breaks the schema.
    """
    try:
        data = json.loads(Path(path).read_text())
    except OSError as exc:
        raise ReportError(f"{path}: cannot be read ({exc.strerror or exc})") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise ReportError(f"{path}: not JSON ({exc})") from None
    validate_report(data, str(path))
    return data

"""A trial's time series (its *trace*): per control tick, what the driver reported, what
the estimator said, and the simulator's ground truth — recorded by every
:class:`~glbench.trials.loop.ControlLoop` made while :func:`recording` is active, in the
format of :mod:`glbench.columnar`.

Columns (:data:`TRACE_COLUMNS`, then the ground truth's):

- ``loop``: which of the trial's control loops the tick is of (0, 1, … in the order they
  were made; a protocol may build one per phase);
- ``t`` [s], ``current_a`` [A], ``encoder_rad`` [rad], ``velocity_rad_s`` [rad/s]: the
  driver's reading after the tick's step;
- ``estimate_force_n`` [N], ``estimate_mode`` (``parallel``, ``enveloping`` or empty),
  ``estimate_theta1_rad`` [rad]: the estimate the tick's command was decided on (NaN and
  empty while no estimator drives: a fixed command, a fixture's phase);
- ``<finger>_<phalanx>_normal_n`` [N]: ground truth, each finger's phalanx (GL-Robot's
  ``proximal``, ``intermediate``, ``distal``; a baseline's ``pad``) against the object;
- ``object_x_m``, ``object_y_m``, ``object_z_m`` [m] and ``object_qx`` … ``object_qw``:
  the object's pose in the world frame (quaternion xyzw, PyBullet's order); NaN without
  an object.

Recording samples the ground truth every tick, which costs a trial about as much again
as its physics; it is off unless asked for.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from glbench.trials.loop import ControlLoop

__all__ = ["TRACE_COLUMNS", "TRACE_FORMAT", "TraceRecorder", "active_recorder", "recording"]

TRACE_FORMAT = "glbench.trace/1"
"""The ``format`` fact of a trial trace file."""
TRACE_COLUMNS = (
    "loop", "t", "current_a", "encoder_rad", "velocity_rad_s",
    "estimate_force_n", "estimate_mode", "estimate_theta1_rad",
)  # fmt: skip
"""The columns every trace has, before its ground truth's."""
POSE_COLUMNS = ("object_x_m", "object_y_m", "object_z_m", "object_qx", "object_qy", "object_qz", "object_qw")
NAN = float("nan")

_ACTIVE: ContextVar[TraceRecorder | None] = ContextVar("glbench_trace_recorder", default=None)


class TraceRecorder:
    """The ticks of a trial's control loops, as columns."""

    def __init__(self) -> None:
        self._loops: dict[int, int] = {}  # id(loop) → its index
        self._rows: list[tuple[Any, ...]] = []
        self._truth: list[dict[str, float]] = []

    def __len__(self) -> int:
        return len(self._rows)

    def record(self, loop: ControlLoop) -> None:
        """Take the tick ``loop`` has just made."""
        index = self._loops.setdefault(id(loop), len(self._loops))
        r = loop.reading
        e = loop.estimate if loop.controller is not None else None
        self._rows.append(
            (
                index, r.t, r.current_a, r.encoder_rad, r.velocity_rad_s,
                NAN if e is None else e.force_n,
                "" if e is None or e.mode is None else e.mode,
                NAN if e is None or e.theta1_rad is None else e.theta1_rad,
            )
        )  # fmt: skip
        truth = getattr(loop.rig, "truth", None)
        sample: dict[str, float] = {}
        if truth is not None:
            s = truth()
            for finger, links in s.contacts.items():
                for link, contact in links.items():
                    sample[f"{finger}_{link}_normal_n"] = contact.normal_n
            pose = (*s.object_pose[0], *s.object_pose[1]) if s.object_pose is not None else (NAN,) * 7
            sample.update(zip(POSE_COLUMNS, (float(v) for v in pose), strict=True))
        self._truth.append(sample)

    def columns(self) -> dict[str, list[Any]]:
        """The trace's columns (:data:`TRACE_COLUMNS`, then the ground truth's, sorted; a
        tick without a truth column has NaN there).
        """
        out: dict[str, list[Any]] = {name: [row[i] for row in self._rows] for i, name in enumerate(TRACE_COLUMNS)}
        names = sorted({k for s in self._truth for k in s} - set(POSE_COLUMNS))
        names += [c for c in POSE_COLUMNS if any(c in s for s in self._truth)]
        for name in names:
            out[name] = [s.get(name, NAN) for s in self._truth]
        return out

    def parquet_bytes(self, facts: dict[str, Any]) -> bytes:
        """The trace as a Parquet file's bytes, with ``facts`` (and its format) as its facts."""
        from glbench.columnar import parquet_bytes

        columns: dict[str, Any] = self.columns()
        columns["loop"] = [int(v) for v in columns["loop"]]
        return parquet_bytes(columns, {"format": TRACE_FORMAT, **facts})


def active_recorder() -> TraceRecorder | None:
    """The recorder the loops made now report to, if :func:`recording` is active."""
    return _ACTIVE.get()


@contextmanager
def recording() -> Iterator[TraceRecorder]:
    """Record the ticks of every control loop made inside the block."""
    recorder = TraceRecorder()
    token = _ACTIVE.set(recorder)
    try:
        yield recorder
    finally:
        _ACTIVE.reset(token)

"""A trial on film: every :class:`~glbench.trials.loop.ControlLoop` made while
:func:`filming` is active hands the film each tick; a frame every ``1 / fps`` of
simulated time shows the scene, seen offscreen by PyBullet's TinyRenderer looking at the
object (:class:`glbench.sim.camera.Camera`; no display needed), beside a panel of the
driver's current and the estimated against the true grip force so far.

The true force is ground truth (the mean of the fingers' normal forces on the object),
drawn for the viewer only; the estimate is the one the tick's command was decided on,
or, where no controller drives, what a passive estimator given to the film says (the
demo's). Played back at ``fps``, the film runs at the simulation's own pace.
"""

from __future__ import annotations

import io
import math
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from glbench.errors import ParameterError

if TYPE_CHECKING:
    from glbench.sim.camera import Camera
    from glbench.trials.loop import ControlLoop

__all__ = ["FPS", "VIDEO_SUFFIXES", "Film", "active_film", "filming"]

FPS = 10.0
"""Frames per simulated second (and per second of playback): a 25 s close at 60 rpm is
250 frames."""
LOOK_ABOVE_M = 0.04
"""The camera looks 40 mm above the object's centre: the fingers and the palm in view."""
PANEL_EVERY = 10
"""The panel's curves take every 10th tick (100 Hz at the 1 kHz control rate)."""
VIDEO_SUFFIXES = (".gif", ".mp4")
"""The video formats: GIF (Pillow, always there) and MP4 (H.264 through ``imageio-ffmpeg``,
the ``video`` extra)."""

_ACTIVE: ContextVar[Film | None] = ContextVar("glbench_film", default=None)


class Film:
    """The frames of a trial and the curves its panel draws.

    Args:
        camera: the offscreen camera (default: :class:`glbench.sim.camera.Camera`'s).
        fps: frames per simulated second.
        estimate_n: where no controller drives, the passive estimate now [N] (or None).
    """

    def __init__(
        self, camera: Camera | None = None, fps: float = FPS, estimate_n: Callable[[], float | None] | None = None
    ) -> None:
        from glbench.sim.camera import Camera

        self.camera = camera if camera is not None else Camera()
        self.fps = fps
        self.estimate_n = estimate_n
        self.frames: list[NDArray[np.uint8]] = []
        self._t: list[float] = []
        self._current: list[float] = []
        self._estimate: list[float] = []
        self._truth: list[float] = []
        self._clock = 0.0  # simulated time across the trial's worlds [s]
        self._world: tuple[int, float] | None = None  # the world ticking now, and its time at the clock's offset
        self._ticks = 0
        self._next_s = 0.0
        self._panel: _Panel | None = None

    def record(self, loop: ControlLoop) -> None:
        """Take the tick ``loop`` has just made (a frame when one is due)."""
        world = loop.rig.world
        if self._world is None or self._world[0] != id(world):
            self._world = (id(world), world.t - self._clock)
        now = world.t - self._world[1]
        self._clock = now
        self._ticks += 1
        due = now + 1e-9 >= self._next_s
        if self._ticks % PANEL_EVERY and not due:
            return
        rig: Any = loop.rig
        estimate = loop.estimate.force_n if loop.controller is not None and loop.estimate is not None else None
        if estimate is None and self.estimate_n is not None:
            estimate = self.estimate_n()
        normals = rig.finger_normals_n() if hasattr(rig, "finger_normals_n") else []
        self._t.append(now)
        self._current.append(loop.reading.current_a)
        self._estimate.append(math.nan if estimate is None else float(estimate))
        self._truth.append(sum(normals) / len(normals) if normals else math.nan)
        if due:
            self._next_s += 1.0 / self.fps
            pose = rig.truth().object_pose if hasattr(rig, "truth") else None
            x, y, z = pose[0] if pose is not None else (0.0, 0.0, 0.1)
            target = (x, y, z + LOOK_ABOVE_M)
            self.frames.append(self._frame(world, target))

    def _frame(self, world: Any, target: Any) -> NDArray[np.uint8]:
        scene = self.camera.render(world, target)
        if self._panel is None:
            self._panel = _Panel(self.camera.width_px, self.camera.height_px)
        panel = self._panel.draw(self._t, self._current, self._estimate, self._truth)
        return np.concatenate([scene, panel], axis=1)

    def encode(self, suffix: str) -> bytes:
        """The film as a ``.gif`` or ``.mp4`` file's bytes.

        Raises:
            ParameterError: for another format, or MP4 without ``imageio-ffmpeg``.
        """
        import imageio.v3 as iio

        if suffix not in VIDEO_SUFFIXES:
            raise ParameterError("video", f"must end in {' or '.join(VIDEO_SUFFIXES)}, got {suffix!r}")
        if not self.frames:
            raise ParameterError("video", "the trial made no frame to film")
        frames = np.stack(self.frames)
        if suffix == ".gif":
            return bytes(iio.imwrite("<bytes>", frames, extension=".gif", duration=1000.0 / self.fps, loop=0))
        try:
            import imageio_ffmpeg  # noqa: F401
        except ImportError:
            raise ParameterError(
                "video", "an .mp4 needs imageio-ffmpeg: pip install 'glbench[video]' (or use .gif)"
            ) from None
        buf = io.BytesIO()
        iio.imwrite(buf, frames, extension=".mp4", fps=self.fps, codec="libx264", macro_block_size=8)
        return buf.getvalue()

    def write(self, path: str | Path) -> Path:
        """Write the film to ``path`` (``.gif`` or ``.mp4``), atomically."""
        from glbench.io import write_atomic

        target = Path(path)
        write_atomic(target, self.encode(target.suffix.lower()))
        return target


class _Panel:
    """The film's side panel: current, and estimated against true force, over time."""

    def __init__(self, width_px: int, height_px: int) -> None:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure

        self.fig = Figure(figsize=(width_px / 100.0, height_px / 100.0), dpi=100)
        self.fig.subplots_adjust(
            left=0.16, right=0.97, top=0.97, bottom=0.14, hspace=0.12
        )  # fixed: no layout per frame
        self.canvas = FigureCanvasAgg(self.fig)
        self.ax_i, self.ax_f = self.fig.subplots(2, 1, sharex=True)
        (self.current,) = self.ax_i.plot([], [], color="C0", lw=0.8)
        (self.estimate,) = self.ax_f.plot([], [], color="C3", lw=1.0, label="estimated")
        (self.truth,) = self.ax_f.plot([], [], color="k", lw=1.0, ls="--", label="true (ground truth)")
        self.ax_i.set_ylabel("current [A]", fontsize=8)
        self.ax_f.set_ylabel("grip force [N]", fontsize=8)
        self.ax_f.set_xlabel("time [s]", fontsize=8)
        self.ax_f.legend(fontsize=7, loc="upper left")
        for ax in (self.ax_i, self.ax_f):
            ax.tick_params(labelsize=7)

    def draw(
        self, t: list[float], current: list[float], estimate: list[float], truth: list[float]
    ) -> NDArray[np.uint8]:
        self.current.set_data(t, current)
        self.estimate.set_data(t, estimate)
        self.truth.set_data(t, truth)
        top_t = max(t[-1], 1.0)
        self.ax_i.set_xlim(0.0, top_t)
        self.ax_i.set_ylim(0.0, max(1.0, 1.1 * max(current)))
        forces = [v for v in (*estimate, *truth) if math.isfinite(v)]
        self.ax_f.set_ylim(0.0, max(10.0, 1.1 * max(forces, default=0.0)))
        self.canvas.draw()
        return np.asarray(self.canvas.buffer_rgba(), dtype=np.uint8)[:, :, :3].copy()


def active_film() -> Film | None:
    """The film the loops made now report to, if :func:`filming` is active."""
    return _ACTIVE.get()


@contextmanager
def filming(**options: Any) -> Iterator[Film]:
    """Film every control loop made inside the block (``options``: :class:`Film`'s)."""
    film = Film(**options)
    token = _ACTIVE.set(film)
    try:
        yield film
    finally:
        _ACTIVE.reset(token)

"""Calibrating ``current-linear`` once per gripper: close on the force sensor at the
gripper's reference gap at a series of current limits, read the sensor and the driver's
current, fit force = gain·current + offset by least squares — what a user does with a
force gauge. The fitted lines ship in ``assets/calibration/current_linear.json``;
``glbench calibrate`` rebuilds them (and ``--check`` compares).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from glbench.data import data_dir
from glbench.driver.types import DriverCommand, DriverReading
from glbench.errors import AssetError
from glbench.sensing.base import Estimate
from glbench.sensing.linear import CurrentLinearCalibration

__all__ = ["CALIBRATION_PATH", "calibrate", "calibrate_all", "load_calibration"]

CALIBRATION_PATH = data_dir("assets") / "calibration" / "current_linear.json"
SETTLE_S = 3.0
"""Each calibration squeeze lasts 3 s: GL-Robot's 1.5° approach at 60 rpm takes about 1 s, the stall 0.2 s."""
AVERAGE_S = 0.3
"""…and the gauge and the current are averaged over its last 0.3 s."""
SEED = 7
"""The calibration's noise seed (any fixed value: the fit must be reproducible)."""


class _Hold:
    name = "fixed"

    def __init__(self, command: DriverCommand) -> None:
        self.command = command

    def step(self, reading: DriverReading, estimate: Estimate) -> DriverCommand:
        return self.command


class _NoEstimate:
    name = "none"

    def update(self, reading: DriverReading) -> Estimate:
        return Estimate(reading.t, 0.0)

    def current_for_force(self, force_n: float) -> None:
        return None


def calibrate(gripper: str, fidelity: str = "transmission") -> dict[str, Any]:
    """Calibrate ``gripper``'s line on its reference set-up
    (:meth:`glbench.grippers.Gripper.reference_bench`); returns it with its points.
    """
    from glbench.grippers import gripper as find
    from glbench.trials.squeeze import run_squeeze

    g = find(gripper)
    info = g.spec
    points = []
    for current in info.calibration_currents_a:
        bench = g.reference_bench(fidelity, SEED)
        try:
            command = DriverCommand(speed_rpm=bench.speed_rpm, current_limit_a=current)
            r = run_squeeze(bench, _NoEstimate(), _Hold(command), SETTLE_S, AVERAGE_S)
        finally:
            bench.rig.world.close()
        points.append([round(r.current_a, 6), round(r.measured_force_n, 6)])
    x = np.array([p[0] for p in points])
    y = np.array([p[1] for p in points])
    gain, offset = np.polyfit(x, y, 1)
    residual = y - (gain * x + offset)
    return {
        "gain_n_per_a": round(float(gain), 6),
        "offset_n": round(float(offset), 6),
        "reference_gap_m": info.reference_gap_m,
        "fidelity": fidelity,
        "points_a_n": points,
        "rms_residual_n": round(float(np.sqrt(np.mean(residual**2))), 6),
    }


def calibrate_all(fidelity: str = "transmission") -> dict[str, Any]:
    """Every gripper's line, as the calibration file holds them."""
    from glbench.grippers import gripper_names

    return {
        "about": "current-linear calibration: force sensor at each gripper's reference gap (glbench calibrate)",
        "grippers": {name: calibrate(name, fidelity) for name in gripper_names()},
    }


def load_calibration(gripper: str, path: Path = CALIBRATION_PATH) -> CurrentLinearCalibration:
    """The shipped line of ``gripper``.

    Raises:
        AssetError: if the file is missing or unreadable, or lacks the gripper.
    """
    try:
        data = json.loads(path.read_text())
        entry = data["grippers"][gripper]
        return CurrentLinearCalibration(
            float(entry["gain_n_per_a"]), float(entry["offset_n"]), float(entry["reference_gap_m"])
        )
    except OSError as exc:
        raise AssetError(f"{path}: cannot be read ({exc.strerror or exc}); run `glbench calibrate`") from None
    except (json.JSONDecodeError, KeyError, TypeError, ValueError) as exc:
        raise AssetError(
            f"{path}: no valid current-linear line for {gripper!r} ({exc}); run `glbench calibrate`"
        ) from None

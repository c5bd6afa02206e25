import math

import numpy as np
import pytest

from glbench.mechanism import DEFAULT_PARAMS, GLRobotParams
from glbench.mechanism.validation import parallel_theta1_range

DEG = math.pi / 180.0


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """The tests marked ``long`` first (the runner's own rule for trials: the longest
    first). On two cores a long test that starts last ends the run alone; started first,
    the other core takes the short tests meanwhile (xdist's worksteal)."""
    items.sort(key=lambda item: item.get_closest_marker("long") is None)


@pytest.fixture(scope="session")
def params() -> GLRobotParams:
    return DEFAULT_PARAMS


def random_configurations(params: GLRobotParams, n: int, seed: int = 0) -> np.ndarray:
    """``(m, 3)`` random joint states inside the ranges, the parallelogram stop respected
    (θ1 + θ2 ≥ α_parallel) and the actuation loop closable; m ≤ n."""
    from glbench.mechanism.kinematics import crank_angle

    rng = np.random.default_rng(seed)
    t1 = rng.uniform(params.theta1_min_rad, params.theta1_max_rad, 4 * n)
    t2 = rng.uniform(params.theta2_min_rad, params.theta2_max_rad, 4 * n)
    t3 = rng.uniform(params.theta3_min_rad, params.theta3_max_rad, 4 * n)
    keep = t1 + t2 >= params.alpha_parallel_rad
    q = np.stack([t1, t2, t3], axis=-1)[keep]
    ok = np.isfinite(crank_angle(params, q[:, 0], q[:, 1], q[:, 2], strict=False))
    return q[ok][:n]


def parallel_samples(params: GLRobotParams, n: int = 50) -> np.ndarray:
    lo, hi = parallel_theta1_range(params)
    return np.linspace(lo, hi, n)


TINY_SQUEEZE = """name = "{name}"
version = 1
kind = "squeeze"

[params]
theta1_deg = [50.0]
set_force_n = [80.0]
baseline_gap_m = [0.05]
settle_s = 1.5
average_s = 0.3
"""


def tiny_squeeze(folder, name: str):
    """A one-point squeeze task (80 N at θ1 = 50°, a 50 mm block for a baseline; 1.5 s),
    written into ``folder`` and loaded."""
    from glbench.bench.spec import load_task

    path = folder / f"{name}.toml"
    path.write_text(TINY_SQUEEZE.format(name=name))
    return load_task(str(path))


class ModesSaid:
    """An estimator that notes every mode it says (the one it wraps does the work)."""

    def __init__(self, inner):
        self.inner, self.modes = inner, set()

    def __getattr__(self, name):
        return getattr(self.inner, name)

    def update(self, reading):
        estimate = self.inner.update(reading)
        self.modes.add(estimate.mode)
        return estimate

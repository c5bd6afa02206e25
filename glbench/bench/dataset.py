"""The sensing dataset: closing grasps on the graded cylinders, generated in the
simulator ("learning from simulation", the paper's section IV-C) for the MS-LSTM's
training and its compensation fit.

One *sequence* is GL-Robot closing at a constant motor speed on a cylinder held by its
fixture, from a little before the switch to :data:`POST_S` after the first contact.
Stored per tick: what the driver reports (time, current, encoder, encoder speed — the
only inputs the estimator will see) and the label the paper gives each step: parallel (0)
until the true θ1 reaches the object's critical angle, enveloping (1) from then on. The
critical angle is where the simulated grasp switches — θ1 at the first proximal or
intermediate contact above :data:`CONTACT_N` (ground truth: it lives here, in
``bench``; ``sensing`` reads only the arrays). Stored per sequence: the object, speed,
seed, the θ1 the encoder was homed at, and the true critical θ1.

Domain randomisation, drawn per sequence from its seed's ``domain`` stream
(:mod:`glbench.seeds`; the driver's noise draws from its ``driver-noise`` stream):
the cylinder's friction (×0.8–1.2) and mass (×0.8–1.2), its placement along the fingers
(±0.5 mm), the start (1.5°–3° of θ1 before the model's switch angle), and how the grasp
is closed — at constant speed under the 3 A ceiling, or (half the sequences) by
the force-feedback controller on the ``ms`` estimator to a set force drawn from
:data:`SET_FORCE_N`: the closings the estimator will see in use, which slow down and
stop as the force nears its set point.

Two sets, as the paper: the *LSTM set* (every family cylinder, ``per_object`` grasps at
one speed; the paper: 16 × 100 at 60 rpm) and the *compensation set* (``per_object``
grasps per object at each of several speeds; the paper: 50 at 50, 60, 70, 80 rpm).

Beyond the paper, the LSTM set also holds parallel grasps, labelled parallel throughout,
at the speeds of :data:`BLOCK_SPEEDS_RPM`: half :data:`BLOCK` (a printed block pinched
between the distal midpoints at a θ1 drawn from :data:`BLOCK_THETA1_DEG`, its friction
from :data:`BLOCK_FRICTION_RANGE`), half :data:`SENSOR` (the force sensor's ball-tipped
posts on their sliding fixture at such a θ1, their faces' friction from that range):
without contacts that do *not* switch the grasp, a classifier learns "the current
rose", which the MS statistics already say.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from multiprocessing import get_context
from typing import Any

import numpy as np
from numpy.typing import NDArray

from glbench.errors import ParameterError
from glbench.seeds import rng as random_stream
from glbench.sensing.data import DATASET_FORMAT, Dataset, load_dataset

__all__ = [
    "BLOCK_FRICTION_RANGE",
    "BLOCK_SPEEDS_RPM",
    "CONTACT_N",
    "DATASET_FORMAT",
    "PINCHES",
    "SENSOR",
    "Dataset",
    "SequenceSpec",
    "generate",
    "generate_sequence",
    "load_dataset",
    "plan_sequences",
]

CONTACT_N = 0.5
"""A proximal or intermediate contact counts from 0.5 N (as the mode-switch kind)."""
POST_S = 0.3
"""The sequence runs 0.3 s past the first contact of any phalanx: the wrap's current rise
(~40 ms to full at 60 rpm, measured) and a stretch of enveloping labels after it."""
CEILING_A = 3.0
"""The closing's current limit: the driver's 3 A continuous rating (never reached in
0.3 s past the contact: ~1.2 A measured on the 40° cylinder at 60 rpm)."""
MAX_S = 5.0
"""Give up on a sequence after 5 s (3° at 50 rpm takes ~1.9 s)."""
FRICTION_SCALE = (0.8, 1.2)
MASS_SCALE = (0.8, 1.2)
RADIAL_OFFSET_M = (-0.0005, 0.0005)
START_BEFORE_DEG = (1.5, 3.0)
FORCE_FEEDBACK_SHARE = 0.5
SET_FORCE_N = (30.0, 200.0)
BLOCK = "block"
"""The object name of a parallel pinch sequence."""
SENSOR = "sensor"
"""The object name of a force-sensor pinch sequence."""
PINCHES = (BLOCK, SENSOR)
"""The parallel pinches of the LSTM set, in equal numbers: a printed block's face and the
sensor's ball-tipped posts settle differently into the pads, and the current shows it
(a model trained on blocks alone calls sensor squeezes enveloping: CHANGELOG)."""
BLOCK_THETA1_DEG = (35.0, 85.0)
"""θ1 of a parallel pinch: the printed blocks of the pull-out bench, 11–100 mm thick."""
BLOCK_FRICTION_RANGE = (0.3, 0.9)
"""The pinched block's friction against the pads, drawn per sequence: a force sensor's
face, a printed block, rubber (issue 16's held-out range); a pinch's current does not
depend on it, but its contact's settling does."""
BLOCK_SPEEDS_RPM = (50.0, 60.0, 70.0, 80.0)
"""The speeds of the LSTM set's pinches: the paper's range, so that a pinch at any speed
of it is seen not to switch (a model trained on pinches at 60 rpm alone calls pinches at
78 rpm enveloping: issue 16)."""


@dataclass(frozen=True)
class SequenceSpec:
    """One grasp to generate: object, speed and the seed that draws its randomisation."""

    object: str
    speed_rpm: float
    seed: int


def plan_sequences(
    objects: Sequence[str], speeds_rpm: Sequence[float], per_object: int, seed: int
) -> list[SequenceSpec]:
    """The grasps of a set: ``per_object`` per object per speed, seeds drawn from ``seed``.

    Raises:
        ParameterError: for an empty list, a speed outside 10–600 rpm or a count < 1.
    """
    if not objects:
        raise ParameterError("objects", "must name at least one cylinder")
    if per_object < 1:
        raise ParameterError("per_object", f"must be >= 1, got {per_object}")
    for v in speeds_rpm:
        if not (math.isfinite(v) and 10.0 <= v <= 600.0):
            raise ParameterError("speeds_rpm", f"must be within 10-600 rpm, got {v!r}")
    if not speeds_rpm:
        raise ParameterError("speeds_rpm", "must give at least one speed")
    seeds = np.random.SeedSequence(seed).generate_state(len(objects) * len(speeds_rpm) * per_object)
    return [
        SequenceSpec(o, float(v), int(seeds[(i * len(speeds_rpm) + j) * per_object + k]))
        for i, o in enumerate(objects)
        for j, v in enumerate(speeds_rpm)
        for k in range(per_object)
    ]


def generate_sequence(spec: SequenceSpec, fidelity: str = "transmission") -> dict[str, Any]:
    """Run one grasp; its readings, labels and facts (see the module's docstring).

    Raises:
        ParameterError: if the object is not a graded cylinder.
    """
    from glbench.control.close import ForceFeedbackClose
    from glbench.driver.types import DriverCommand, DriverReading
    from glbench.sensing.ms import MSEstimator
    from glbench.sim.fixtures import Holder
    from glbench.trials.loop import ControlLoop
    from glbench.trials.pull import BLOCK_FRICTION, gl_block_bench, gl_cylinder_bench
    from glbench.trials.squeeze import gl_robot_squeeze_bench

    rng = random_stream(spec.seed, "domain")  # the driver's noise draws from its own stream
    start_before = float(rng.uniform(*START_BEFORE_DEG))
    friction = float(rng.uniform(*FRICTION_SCALE))
    held: int | None = None  # the object the fixture holds while the fingers close
    if spec.object in PINCHES:
        theta1_deg = float(rng.uniform(*BLOCK_THETA1_DEG))
        face_friction = float(rng.uniform(*BLOCK_FRICTION_RANGE))
        if spec.object == BLOCK:
            pull = gl_block_bench(
                theta1_deg, spec.speed_rpm, fidelity, spec.seed,
                open_deg=start_before, friction_scale=face_friction / BLOCK_FRICTION,
            )  # fmt: skip
            bench, held = pull.squeeze, pull.obj
        else:  # the sensor's posts are their own fixture
            bench = gl_robot_squeeze_bench(
                theta1_deg, spec.speed_rpm, fidelity, spec.seed, open_deg=start_before, face_friction=face_friction
            )
    else:
        pull = gl_cylinder_bench(
            spec.object, spec.speed_rpm, fidelity, spec.seed,
            start_before_deg=start_before,
            radial_offset_m=float(rng.uniform(*RADIAL_OFFSET_M)),
            friction_scale=friction,
            mass_scale=float(rng.uniform(*MASS_SCALE)),
        )  # fmt: skip
        bench, held = pull.squeeze, pull.obj
    force_feedback = bool(rng.uniform() < FORCE_FEEDBACK_SHARE)
    set_force = float(rng.uniform(*SET_FORCE_N)) if force_feedback else None
    rig = bench.rig
    try:
        if held is not None:
            Holder(rig.world, held)
        loop = ControlLoop(rig, command=DriverCommand(speed_rpm=spec.speed_rpm, current_limit_a=CEILING_A))
        if set_force is not None:  # the force-feedback closing: ms and its controller
            loop.drive(MSEstimator(bench.setup), ForceFeedbackClose(set_force, spec.speed_rpm, CEILING_A))
        t: list[float] = []
        current: list[float] = []
        encoder: list[float] = []
        velocity: list[float] = []
        contact_index: int | None = None  # the first proximal or intermediate contact: the switch
        touch_index: int | None = None  # the first contact of any phalanx
        critical: float | None = None

        def record(reading: DriverReading) -> None:
            nonlocal contact_index, touch_index, critical
            i = len(t)
            t.append(reading.t)
            current.append(reading.current_a)
            encoder.append(reading.encoder_rad)
            velocity.append(reading.velocity_rad_s)
            if touch_index is None or contact_index is None:
                normals = rig.phalanx_normals_n()  # type: ignore[attr-defined]
                if touch_index is None and max(n for finger in normals for n in finger) > CONTACT_N:
                    touch_index = i
                if max(n for finger in normals for n in finger[:2]) > CONTACT_N:  # a proximal or intermediate
                    contact_index, critical = i, float(rig.truth().theta_rad["r"][0])  # type: ignore[attr-defined]

        loop.observers.append(record)
        loop.run(MAX_S, until=lambda i: touch_index is not None and (i - touch_index) * loop.dt_s >= POST_S)
    finally:
        rig.world.close()
    n = len(t)
    labels = np.zeros(n, dtype=np.uint8)
    if contact_index is not None:
        labels[contact_index:] = 1
    return {
        "object": spec.object,
        "controller": "speed" if set_force is None else "force-feedback",
        "set_force_n": set_force,
        "speed_rpm": spec.speed_rpm,
        "seed": spec.seed,
        "start_theta1_rad": float(bench.setup.start_theta1_rad or math.nan),
        "gap_m": float(bench.setup.gap_m),
        "true_switch_theta1_rad": critical,
        "t": np.asarray(t),
        "current_a": np.asarray(current),
        "encoder_rad": np.asarray(encoder),
        "velocity_rad_s": np.asarray(velocity),
        "label": labels,
    }


def _run(args: tuple[SequenceSpec, str]) -> dict[str, Any]:
    return generate_sequence(*args)


def generate(
    plan: Sequence[SequenceSpec],
    *,
    fidelity: str = "transmission",
    workers: int = 1,
    meta: dict[str, Any] | None = None,
    log: Callable[[str], None] | None = None,
) -> Dataset:
    """Generate the sequences of ``plan`` (in its order, whatever the workers); ``log``
    hears the progress (done, elapsed, ETA) every 100 sequences.
    """
    import time

    import glbench

    jobs = [(s, fidelity) for s in plan]
    results: list[dict[str, Any]] = []
    start = time.perf_counter()

    def done(r: dict[str, Any]) -> None:
        results.append(r)
        if log is not None and (len(results) % 100 == 0 or len(results) == len(jobs)):
            elapsed = time.perf_counter() - start
            eta = elapsed * (len(jobs) - len(results)) / len(results)
            log(f"{len(results)}/{len(jobs)} sequences ({elapsed:.0f} s, ETA {eta:.0f} s)")

    if workers > 1:
        with ProcessPoolExecutor(workers, mp_context=get_context("spawn")) as pool:
            for r in pool.map(_run, jobs, chunksize=4):
                done(r)
    else:
        for j in jobs:
            done(_run(j))
    lengths = [len(r["t"]) for r in results]
    arrays: dict[str, NDArray[Any]] = {
        k: np.concatenate([r[k] for r in results]) if results else np.zeros(0)
        for k in ("t", "current_a", "encoder_rad", "velocity_rad_s", "label")
    }
    arrays["offsets"] = np.concatenate([[0], np.cumsum(lengths)]).astype(np.int64)
    facts = (
        "object",
        "controller",
        "set_force_n",
        "speed_rpm",
        "seed",
        "start_theta1_rad",
        "gap_m",
        "true_switch_theta1_rad",
    )
    sequences = [{k: r[k] for k in facts} for r in results]
    full_meta = {"format": DATASET_FORMAT, "glbench": glbench.__version__, "fidelity": fidelity, **(meta or {})}
    return Dataset(arrays, sequences, full_meta)

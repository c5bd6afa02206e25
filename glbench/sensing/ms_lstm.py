"""``ms-lstm``: the paper's sensorless estimator (section III, Figs. 5–9) — the current
filtered (median, mean, delay array), its statistics (MS), the LSTM's per-tick mode
label, the compensated critical θ1, and the contact forces from the mechanism model.

Per tick:

1. the features (:class:`~glbench.sensing.features.FeatureStream`);
2. the MS statistics of the filtered current: the surge marks the first contact; θ1 at
   the surge (from the homed encoder on the parallel path) is where a parallel grasp
   met the object;
3. the streaming LSTM (:class:`~glbench.sensing.switch.SwitchDetector`): the first tick
   it labels enveloping is the switch; the critical θ1 there is compensated for speed
   and size (Fig. 8) and held from then on — unless the geometry rules it out: no
   object of the set-up's width can touch the intermediate or the proximal phalanx
   there. A switch on the intermediate (case 2) is believed once the distal has turned
   in (:data:`TURN_IN_RAD`): a block pinched between the distal pads has the same
   geometry at the contact, but there the motor stalls with the distal on its stop.
   Until then the mode stays parallel, and the MS statistics still watch for the
   surge: the LSTM may confirm a pinch's "switch" before they see its contact.

The force (one finger's summed normal force on the object, as the cylinder dynamometer
of the paper's multi-point set-up, Fig. 10-D, reads it):

* no surge, no switch: 0 (nothing touched);
* surge, parallel: Eq. 34 in parallel mode at the present θ1 from the encoder with τa
  from the current (:class:`~glbench.sensing.model.ForceLine`, as ``model`` and ``ms``
  at a fixed θ1; the pads of a compliant object keep closing after the contact), with
  the pads sliding on along the object's face, their friction at the set-up's
  coefficient at the edge of its cone: the frictionless force times 1/(1 + μ·cot θ1)
  (:attr:`~glbench.sensing.model.ForceLine.friction_factor`);
* surge and a switch not yet believed: the frictionless parallel statics, times what
  the set-up's friction leaves of the first phalanx's force as it creeps on with θ1
  closing (:attr:`EnvelopingForce.creep_factor`; 1 where the set-up states none). The
  wrap's statics with the distal off the object has that friction; frictionless and
  with the distal on its stop, it is the parallel statics at the switch angle (the
  intermediate pads stand on the distal pads' line and move with them);
* enveloping: θ1 fixed at the compensated switch angle, θ2 on the rocker plate's stop
  and θ3 from the actuator position (the crank angle from the encoder through the
  lead screw and slider-crank, then the actuation loop closed with θ1, θ2 locked:
  :func:`~glbench.mechanism.kinematics.theta3_from_actuator`), τa from the current, and
  the contact forces by the power balance over the motions the grasp leaves
  (:func:`~glbench.mechanism.statics.constrained_contact_forces`), with the pads'
  Coulomb friction on the object at the set-up's coefficient, at the edge of its cone
  and against each pad's slide as the wrap loads it (:data:`FRICTION_SLIP`; 0, the
  paper's frictionless Eq. 34, where the set-up states none). Which phalanx met
  the object follows from the switch angle and the set-up's width
  (:class:`EnvelopingForce`):

  - the intermediate (case 2, the paper's common one): an object of that width spans
    the upright intermediate pads at the switch. The distal turns in and presses where
    a cylinder of that width touches its pad line at the present θ3
    (:func:`disc_arms`); the motions left are θ1 turning with θ2 against it on the
    rocker plate's stop, and θ3. The first gives the intermediate's force whatever its
    contact arm (k2 drops out of that balance), the second the distal's. Until the
    wrap's statics puts a positive force on the distal, it has not reached the object:
    the intermediate's force with θ3 held where the loop puts it.
  - the proximal (case 3): the proximal contact force with the intermediate and distal
    phalanges out of contact: θ1 turning with the intermediate kept on the rocker
    plate's stop (θ̇2 = −θ̇1) and θ3 held where the loop puts it — not the paper's
    row-and-column deletion, which ignores the stop and leaves θ1 turning alone. The
    proximal contact arm k1 is where a cylinder of the set-up's width, on the
    centreline, touches the proximal phalanx at the switch angle; where the statics
    presses the distal too, it presses where that cylinder's centre projects onto its
    pad line (:func:`wrap_arms`), as in case 2.

The current in each force above is the load's: the filtered current less the current the
rotor's own acceleration draws, J·ω̇ / k_t from the encoder's speed over the current
filter's window (:class:`~glbench.sensing.features.AccelerationCurrent`). A rotor
slowing against a contact hands the screw its momentum on top of what the current
drives; one speeding up takes part of the current.

While the motor stands (:data:`STANDING_RAD_S`) the estimate is the larger of the above and
the one at the latest tick it moved: the self-locking screw holds at least what the
present current would drive, and without motion the load has not changed.

The force is affine in the current at each crank angle; at the switch the estimator
tabulates the coefficients over the crank's remaining travel (the distal's force, which
picks the branch, and the summed force of each branch), so that a tick costs four
interpolations.

The model file (:func:`load_model`) holds the LSTM's state dict, the compensation,
metadata and the SHA-256 of them all; it is read with ``torch.load(weights_only=True)``,
every field is checked and the digest recomputed.
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import io
import json
import math
import os
import pathlib
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import torch

from glbench.data import data_dir
from glbench.driver.motor import DEFAULT_MOTOR, MotorParams
from glbench.driver.types import DriverReading
from glbench.errors import GLBenchError, ParameterError
from glbench.mechanism import DEFAULT_PARAMS, GLRobotParams
from glbench.mechanism.drive import actuator_torque
from glbench.mechanism.kinematics import nut_position, theta3_from_actuator
from glbench.mechanism.scalar import LinearTable
from glbench.mechanism.statics import Stop, constrained_contact_forces, tangential_jacobian
from glbench.mechanism.workspace import crank_travel, pad_faces, parallel_gap
from glbench.sensing.base import Estimate, GraspSetup
from glbench.sensing.features import AccelerationCurrent, Features, FeatureStream
from glbench.sensing.lstm import FEATURES, PAPER_INPUTS, ModeLSTM
from glbench.sensing.model import ForceLine, force_line_near, model_current_for_force, theta1_for_gap
from glbench.sensing.ms import CurrentStatistics, ParallelPath
from glbench.sensing.switch import Compensation, SwitchDetector

__all__ = [
    "DEFAULT_MODEL_PATH",
    "FRICTION_SLIP",
    "MODEL_FORMAT",
    "EnvelopingForce",
    "MSLSTMEstimator",
    "MSLSTMModel",
    "content_sha256",
    "disc_arms",
    "load_model",
    "model_in_use",
    "save_model",
    "use_model",
    "using_model",
    "wrap_arms",
]

MODEL_FORMAT = 2
"""2: the file carries the SHA-256 of its contents."""
MODEL_KIND = "glbench-ms-lstm"
MIN_ARM_FRACTION = 0.1
"""A proximal contact closer to O1 than a tenth of L1 is not believed (k1 → 0 makes
Eq. 34 singular, the paper's k1·k2·k3 ≠ 0); a distal contact arm is kept above a tenth
of L3 for the same reason."""
STANDING_RAD_S = 0.2
"""The motor stands below this speed [rad/s] of the driver's estimate: 2 rpm, a third of
force feedback's crawl at 60 rpm (a tenth of it, 0.63 rad/s). A self-locked rotor's
estimate decays to 0 within a few of the speed filter's time constants. The reading's
own speed decides, so the estimate held is one whose filtered current was all taken
while the motor moved."""

TURN_IN_RAD = math.radians(6.0)
"""A case-2 switch is believed once the distal has turned in by 6° (θ3 from the encoder
with θ1 and θ2 locked at the compensated switch angle): the intermediate-first wrap
turns it in by 11°–16° before it reaches the graded cylinders (33° and 48° for their
inscribed hexagons and squares), while a block pinched between the distal pads — as
wide as it spans the intermediate pads, the same geometry at the contact — holds the
distal on its stop and stalls the motor. The drive train gives under a pinch, and the
crank's creep reads as up to 3.7° of θ3 at 200 N (measured: the CHANGELOG gives the
figures); in proportion to the force, about 5.6° at the 300 N the current ceiling allows."""
CASE2_RADIUS_TOLERANCE_M = 0.002
"""A switch is case 2 (the intermediate met the object first) where the set-up's radius
is within 2 mm of the one that spans the upright intermediate pads at the switch angle
(about 2° of θ1 at the family's angles, twenty times the compensated angle's error)."""
FRICTION_SLIP: dict[str, tuple[float, float, float]] = {"first": (1.0, -1.0, 0.0), "distal": (0.0, 0.0, 1.0)}
"""The joint motion (θ̇1, θ̇2, θ̇3) each contact's pad slides along while a wrap loads it,
which sets its friction's direction (at the edge of its cone: a compliant pad slides a
little as its load grows): the first phalanx to meet the object creeps on with θ1 closing
and θ2 on the rocker plate's stop, the distal turns in with θ3. Chosen by measurement
against the dynamometer at ``transmission`` (the CHANGELOG gives the figures): sliding
the distal with the first phalanx's creep instead gave a cylinder's wrap a negative
intermediate force."""
DEFAULT_MODEL_PATH = data_dir("assets") / "sensing" / "ms_lstm.pt"
"""The trained model shipped with glbench (``glbench sensing train`` writes it)."""


@dataclass
class MSLSTMModel:
    """A trained MS-LSTM: the LSTM, the compensation and how they were made."""

    lstm: ModeLSTM
    compensation: Compensation
    meta: dict[str, Any] = field(default_factory=dict)
    sha256: str = ""
    """The SHA-256 of the file's contents it was read from (:func:`content_sha256`; empty
    for a model not read from a file)."""


def content_sha256(payload: dict[str, Any]) -> str:
    """The SHA-256 of what a model file holds: every tensor of its state dict (name,
    dtype, shape, bytes, in name order) and, as canonical JSON, its kind, format, size,
    inputs, compensation and metadata. A flipped byte anywhere in them changes it.
    """
    digest = hashlib.sha256()
    header = {k: payload.get(k) for k in ("kind", "format", "hidden", "inputs", "compensation", "meta")}
    digest.update(json.dumps(header, sort_keys=True, separators=(",", ":"), default=str).encode())
    state = payload.get("state_dict")
    tensors: dict[str, Any] = state if isinstance(state, dict) else {}
    for name in sorted(tensors):
        tensor = tensors[name]
        if not isinstance(tensor, torch.Tensor):
            digest.update(f"{name}:not a tensor".encode())
            continue
        t = tensor.detach().contiguous().cpu()
        digest.update(f"{name}:{t.dtype}:{tuple(t.shape)}:".encode())
        digest.update(t.reshape(-1).view(torch.uint8).numpy().tobytes() if t.numel() else b"")
    return digest.hexdigest()


def save_model(path: pathlib.Path, model: MSLSTMModel) -> None:
    """Write ``model`` to ``path`` (a torch file of plain data: tensors, numbers, strings),
    with the SHA-256 of its contents (:func:`content_sha256`).
    """
    payload: dict[str, Any] = {
        "kind": MODEL_KIND,
        "format": MODEL_FORMAT,
        "hidden": model.lstm.hidden,
        "inputs": list(model.lstm.inputs),
        "state_dict": {k: v.detach().clone() for k, v in model.lstm.state_dict().items()},
        "compensation": model.compensation.to_dict(),
        "meta": model.meta,
    }
    payload["sha256"] = content_sha256(payload)
    buffer = io.BytesIO()  # saved in memory: the archive's inner name does not follow the path
    torch.save(payload, buffer)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_bytes(buffer.getvalue())
    tmp.replace(path)


def _reason(exc: BaseException) -> str:
    """The telling sentence of a load error: torch's weights-only refusal says what it
    met after ``WeightsUnpickler error:`` (on that line or the next), past its advice.
    """
    lines = [ln.strip() for ln in str(exc).splitlines() if ln.strip()]
    marker = "WeightsUnpickler error:"
    at = next((i for i, ln in enumerate(lines) if marker in ln), None)
    if at is None:
        told = lines[0] if lines else ""
    else:
        told = lines[at].split(marker, 1)[1].strip() or (lines[at + 1] if at + 1 < len(lines) else "")
    return f"{type(exc).__name__}: {told.split('. ')[0][:200]}"


def _bad(path: pathlib.Path, why: str) -> ParameterError:
    return ParameterError("model", f"{path}: {why}")


_MODEL_IN_USE: list[pathlib.Path] = [DEFAULT_MODEL_PATH]
"""The process's model file, the only element (set by :func:`use_model`)."""


def use_model(path: os.PathLike[str] | str | None) -> pathlib.Path:
    """Make ``path`` (``None``: the shipped model) the model file that ``ms-lstm``
    estimators of this process load by default (``glbench run --model``); it is read
    and checked first. Returns the path in use.

    Raises:
        ParameterError: as :func:`load_model`.
    """
    chosen = DEFAULT_MODEL_PATH if path is None else pathlib.Path(path)
    load_model(chosen)
    _MODEL_IN_USE[0] = chosen
    return chosen


@contextlib.contextmanager
def using_model(path: os.PathLike[str] | str | None) -> Iterator[pathlib.Path]:
    """:func:`use_model` for the length of a ``with`` block, then the model in use before."""
    previous = model_in_use()
    try:
        yield use_model(path)
    finally:
        _MODEL_IN_USE[0] = previous


def model_in_use() -> pathlib.Path:
    """The model file ``ms-lstm`` estimators load by default (:func:`use_model`)."""
    return _MODEL_IN_USE[0]


def load_model(path: os.PathLike[str] | str | None = None) -> MSLSTMModel:
    """Read a model file written by :func:`save_model` (by default the one in use:
    :func:`use_model`).

    Raises:
        ParameterError: naming the file and what is wrong: missing, not a torch file,
            holding objects other than plain data, another kind or format, a state dict
            that does not fit the LSTM, a malformed compensation, or contents that do not
            match their SHA-256 (a corrupt or edited file).
    """
    p = _MODEL_IN_USE[0] if path is None else pathlib.Path(path)
    try:
        stat = p.stat()
    except OSError as exc:
        raise _bad(p, "no model file there (train one: `glbench sensing train`)") from exc
    return _load_cached(str(p), stat.st_size, stat.st_mtime_ns)


@functools.lru_cache(maxsize=8)
def _load_cached(path_str: str, size: int, mtime_ns: int) -> MSLSTMModel:
    p = pathlib.Path(path_str)
    try:
        payload = torch.load(p, weights_only=True, map_location="cpu")
    except Exception as exc:  # torch raises what its unpickler meets (KeyError on a text file)
        raise _bad(p, f"not a readable glbench model file ({_reason(exc)})") from exc
    if not isinstance(payload, dict):
        raise _bad(p, f"holds a {type(payload).__name__}, not a model record")
    if payload.get("kind") != MODEL_KIND:
        raise _bad(p, f"kind {payload.get('kind')!r}, expected {MODEL_KIND!r}")
    if payload.get("format") != MODEL_FORMAT:
        raise _bad(p, f"format {payload.get('format')!r}, this glbench reads format {MODEL_FORMAT}")
    hidden = payload.get("hidden")
    if isinstance(hidden, bool) or not isinstance(hidden, int) or not 1 <= hidden <= 1024:
        raise _bad(p, f"hidden must be an integer 1-1024, got {hidden!r}")
    inputs = payload.get("inputs")
    if not isinstance(inputs, list) or tuple(inputs) not in (PAPER_INPUTS, FEATURES):
        raise _bad(p, f"inputs must be {list(PAPER_INPUTS)} or {list(FEATURES)}, got {inputs!r}")
    lstm = ModeLSTM(hidden, tuple(inputs))
    state = payload.get("state_dict")
    if not isinstance(state, dict):
        raise _bad(p, "state_dict is missing")
    try:
        lstm.load_state_dict(state)
    except (RuntimeError, TypeError, KeyError) as exc:
        raise _bad(p, f"state_dict does not fit a {hidden}-unit LSTM ({str(exc).splitlines()[0][:160]})") from exc
    if not all(bool(torch.isfinite(v).all()) for v in lstm.state_dict().values()):
        raise _bad(p, "state_dict holds non-finite weights")
    if float(lstm.input_std.min()) <= 0.0:
        raise _bad(p, "input_std must be > 0")
    try:
        compensation = Compensation.from_dict(payload.get("compensation") or {})
    except GLBenchError as exc:
        raise _bad(p, str(exc)) from exc
    meta = payload.get("meta")
    if payload.get("sha256") != content_sha256(payload):
        raise _bad(p, "its contents do not match their SHA-256: the file is corrupt or was edited")
    lstm.eval()
    return MSLSTMModel(lstm, compensation, meta if isinstance(meta, dict) else {}, str(payload["sha256"]))


class EnvelopingForce:
    """One finger's summed normal force after the switch as a function of crank angle
    and current, tabulated over the crank's travel from the switch (see the module's
    docs). Which phalanx met the object first follows from the switch angle and the
    set-up's width: a cylinder that spans the gap between the upright intermediate pads
    at θ1 — the parallel gap there, within 2 × :data:`CASE2_RADIUS_TOLERANCE_M` — met the
    intermediate (case 2), one that reaches the proximal pad's line from the centreline
    met the proximal (case 3).

    Args:
        theta1_rad: the compensated critical θ1 [rad].
        width_m: the object's width as the set-up states it [m] (a cylinder's diameter).
        theta_a_from_rad: the crank angle at the switch [rad].
        friction: the pads' friction on the object as the set-up states it (0:
            frictionless, Eq. 34). The contacts slide as the wrap loads them, so their
            friction stands at the edge of its cone (:data:`FRICTION_SLIP`).
        samples: table points.

    Raises:
        ParameterError: if such an object can touch neither phalanx there (the estimator
            then keeps the grasp parallel).
    """

    def __init__(
        self,
        theta1_rad: float,
        width_m: float,
        theta_a_from_rad: float,
        params: GLRobotParams = DEFAULT_PARAMS,
        motor: MotorParams = DEFAULT_MOTOR,
        samples: int = 64,
        friction: float = 0.0,
    ) -> None:
        if not (math.isfinite(friction) and friction >= 0.0):
            raise ParameterError("setup.friction", f"must be a finite number >= 0, got {friction!r}")
        radius = 0.5 * width_m
        # the intermediate pads stand on the distal pads' line in parallel mode: an object
        # that spans them at θ1 is as wide as the parallel gap there
        spans = abs(radius - 0.5 * float(parallel_gap(params, theta1_rad))) <= CASE2_RADIUS_TOLERANCE_M
        self.case = 2 if spans else 3
        self.k1_m = proximal_arm(params, theta1_rad, radius)
        if self.case == 3 and not MIN_ARM_FRACTION * params.l1_m <= self.k1_m <= params.l1_m:
            raise ParameterError(
                "setup.gap_m",
                f"a {width_m * 1e3:.1f} mm object can touch neither the intermediate nor the proximal phalanx at "
                f"θ1 = {math.degrees(theta1_rad):.1f}° (k1 = {self.k1_m * 1e3:.1f} mm)",
            )
        theta2 = params.alpha_parallel_rad - theta1_rad
        _, top = crank_travel(params)
        grid = np.linspace(theta_a_from_rad, max(top, theta_a_from_rad + 1e-6), samples)
        theta3 = np.full_like(grid, params.theta3_min_rad)
        ok = np.zeros(samples, dtype=bool)
        for i, ta in enumerate(grid):  # where the loop still closes with θ1, θ2 locked
            try:
                theta3[i] = float(theta3_from_actuator(params, ta, theta1_rad, theta2))
                ok[i] = theta3[i] <= params.theta3_max_rad
            except GLBenchError:
                ok[i] = False
        last = int(np.argmin(ok)) if not ok.all() else samples
        grid, theta3 = grid[: max(last, 1)], np.maximum(theta3[: max(last, 1)], params.theta3_min_rad)
        t1, t2 = np.full_like(grid, theta1_rad), np.full_like(grid, theta2)
        # τa = g(θa)·(kt·i − dry friction): every force is affine in the current
        gain = np.asarray(actuator_torque(params, 1.0, grid))
        kt, c = motor.torque_constant_nm_per_a, motor.coulomb_friction_nm

        def affine(forces: Callable[[np.ndarray], np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
            """(offset [N], slope [N/A]) of ``forces(τa)`` in the current."""
            at_0 = forces(np.zeros_like(grid))
            per_tau = forces(np.ones_like(grid)) - at_0
            return at_0 - per_tau * gain * c, per_tau * gain * kt

        self.theta_a, self.theta3_rad = grid, theta3
        # the first phalanx on the object and the rocker plate's stop; the distal turns in
        # and presses where the cylinder touches its pad line
        first = 2 if self.case == 2 else 1  # the intermediate (case 2) or the proximal (case 3)
        arms = np.array([wrap_arms(params, self.case, theta1_rad, radius, a) for a in theta3])
        k = np.zeros((len(grid), 3))
        k[:, first - 1], k[:, 2] = arms[:, 0], arms[:, 1]
        alone = (first == 1, first == 2, False)

        both = (first == 1, first == 2, True)
        mu = self._friction(params, t1, t2, theta3, k, first, friction) if friction > 0.0 else None

        def wrapped(tau_a: np.ndarray) -> np.ndarray:  # both pressing: (f_first, f3)
            out = constrained_contact_forces(params, tau_a, t1, t2, theta3, k, both, (Stop.PARALLELOGRAM,), mu)
            return np.asarray(out.forces_n[..., [first - 1, 2]])

        def turning(tau_a: np.ndarray, mu: np.ndarray | None = mu) -> np.ndarray:
            # the distal off the object, θ3 held where the loop puts it
            stops = (Stop.PARALLELOGRAM, Stop.THETA3_HELD)
            return np.asarray(
                constrained_contact_forces(params, tau_a, t1, t2, theta3, k, alone, stops, mu).forces_n[..., first - 1]
            )

        self.offset_n, self.slope_n_per_a = affine(lambda tau: wrapped(tau).sum(axis=-1))
        self._distal = affine(lambda tau: wrapped(tau)[..., 1])
        self._turning = affine(turning)
        self.creep_factor = 1.0
        """What the set-up's friction leaves of the first phalanx's force (1 where it states
        none) as the contact creeps on with θ1 closing (:data:`FRICTION_SLIP`), its friction
        at the edge of its cone: the wrap's statics with the distal off the object, with
        the friction over without it (on the parallel path, 1/(1 + μ·cot θ1))."""
        if mu is not None:
            without = affine(lambda tau: turning(tau, None))
            self.creep_factor = float(self._turning[1][0] / without[1][0])

    @staticmethod
    def _friction(
        params: GLRobotParams,
        t1: np.ndarray,
        t2: np.ndarray,
        theta3: np.ndarray,
        k: np.ndarray,
        first: int,
        friction: float,
    ) -> np.ndarray:
        """μ·s per phalanx at each table point (:func:`constrained_contact_forces`): each
        contact's pad slides along the motion of :data:`FRICTION_SLIP`, and friction on
        the object points the way its pad slides.
        """
        jt = tangential_jacobian(params, t1, t2, theta3, k)
        mu = np.zeros((len(t1), 3))
        for phalanx, motion in ((first, FRICTION_SLIP["first"]), (3, FRICTION_SLIP["distal"])):
            mu[:, phalanx - 1] = friction * np.sign(jt[:, phalanx - 1, :] @ np.asarray(motion))
        return mu

    def distal_angle_rad(self, theta_a_rad: float) -> float:
        """θ3 [rad] where the loop puts it at crank angle ``theta_a_rad``, θ1 and θ2 locked."""
        return float(np.interp(theta_a_rad, self.theta_a, self.theta3_rad))

    def force_n(self, theta_a_rad: float, current_a: float) -> float:
        """A finger's summed normal force [N] (never below 0): the first phalanx's and the
        distal's where the distal presses (its force from the wrap's statics is positive),
        the first phalanx's alone where it does not.
        """
        d0 = float(np.interp(theta_a_rad, self.theta_a, self._distal[0]))
        d1 = float(np.interp(theta_a_rad, self.theta_a, self._distal[1]))
        offset, slope = (self.offset_n, self.slope_n_per_a) if d0 + d1 * current_a > 0.0 else self._turning
        a = float(np.interp(theta_a_rad, self.theta_a, offset))
        b = float(np.interp(theta_a_rad, self.theta_a, slope))
        return max(0.0, a + b * current_a)


def proximal_arm(params: GLRobotParams, theta1_rad: float, radius_m: float) -> float:
    """k1 [m]: where a disc of ``radius_m`` centred on the hand's centreline touches the
    proximal pad face's line at θ1 (parallel pose) — beyond the phalanx (< 0 or > L1)
    where no such disc can touch it.
    """
    faces = pad_faces(params, theta1_rad, params.alpha_parallel_rad - theta1_rad, 0.0)
    start, d, n = faces.start[0], faces.direction[0], faces.normal[0]
    # centre = start + t·d + r·n on the centreline: u = −(palm half width) in the finger frame
    return float((-params.palm_half_width_m - start[0] - radius_m * n[0]) / d[0])


def disc_arms(params: GLRobotParams, theta: tuple[float, float, float], radius_m: float) -> tuple[float, float]:
    """(k2, k3) [m]: where a disc of ``radius_m`` that touches both the intermediate and
    the distal pad faces' lines at ``theta`` touches each — the distal's clipped to the
    phalanx ([a tenth of L3, L3]; where the two lines are near parallel the disc lies
    far out and k3 is L3).
    """
    faces = pad_faces(params, *theta)
    s2, d2, n2 = (np.asarray(v[1], dtype=float) for v in (faces.start, faces.direction, faces.normal))
    s3, d3, n3 = (np.asarray(v[2], dtype=float) for v in (faces.start, faces.direction, faces.normal))
    a = np.array([n2, n3])
    if abs(float(np.linalg.det(a))) < 1e-9:
        return float(params.l2_m), float(params.l3_m)
    centre = np.linalg.solve(a, [radius_m + float(s2 @ n2), radius_m + float(s3 @ n3)])  # (c − s)·n = r on both
    k2 = float((centre - s2) @ d2)
    k3 = float((centre - s3) @ d3)
    return k2, min(max(k3, MIN_ARM_FRACTION * params.l3_m), params.l3_m)


def wrap_arms(
    params: GLRobotParams, case: int, theta1_rad: float, radius_m: float, theta3_rad: float
) -> tuple[float, float]:
    """(k of the first phalanx, k3) [m] of a cylinder of ``radius_m`` that switched the grasp
    at θ1 (θ2 on the rocker plate's stop) with the distal at ``theta3_rad``: in case 2 the
    disc that touches both the intermediate and the distal pad lines (:func:`disc_arms`);
    in case 3 the disc on the centreline that touches the proximal pad line
    (:func:`proximal_arm`), the distal's arm where the disc's centre projects onto its pad
    line (clipped as there).
    """
    theta2 = params.alpha_parallel_rad - theta1_rad
    if case == 2:
        return disc_arms(params, (theta1_rad, theta2, theta3_rad), radius_m)
    k1 = proximal_arm(params, theta1_rad, radius_m)
    parallel = pad_faces(params, theta1_rad, theta2, 0.0)
    centre = parallel.start[0] + k1 * parallel.direction[0] + radius_m * parallel.normal[0]
    faces = pad_faces(params, theta1_rad, theta2, theta3_rad)
    k3 = float(np.dot(centre - faces.start[2], faces.direction[2]))
    return k1, min(max(k3, MIN_ARM_FRACTION * params.l3_m), params.l3_m)


class _CrankFromEncoder:
    """θa from the encoder: the nut's position (:meth:`ParallelPath.nut_m`) inverted on
    the slider-crank's table.
    """

    def __init__(self, params: GLRobotParams, path: ParallelPath, samples: int = 721) -> None:
        lo, hi = crank_travel(params)
        ta = np.linspace(lo, hi, samples)
        s = np.asarray(nut_position(params, ta))
        order = np.argsort(s)
        self._s, self._ta = s[order], ta[order]
        self._table = LinearTable(self._s.tolist(), self._ta.tolist())  # numpy.interp's bits, per tick
        self._path = path

    def theta_a(self, encoder_rad: float) -> float:
        return self._table(self._path.nut_m(encoder_rad))


class MSLSTMEstimator:
    """The ``ms-lstm`` estimator for GL-Robot.

    Args:
        setup: the set-up (its start θ1 homes the encoder; its gap is the object's width;
            its friction enters the enveloping statics).
        model: the trained model (default: the shipped one).
        params: GL-Robot's parameters.
        motor: the motor's parameters.
    """

    name = "ms-lstm"

    def __init__(
        self,
        setup: GraspSetup,
        model: MSLSTMModel | None = None,
        params: GLRobotParams = DEFAULT_PARAMS,
        motor: MotorParams = DEFAULT_MOTOR,
    ) -> None:
        self.model = model if model is not None else load_model()
        self.setup = setup
        self.params, self.motor = params, motor
        self._setup_theta1 = theta1_for_gap(params, setup.gap_m)
        self._setup_line = ForceLine(self._setup_theta1, params, motor, setup.friction)
        start = setup.start_theta1_rad if setup.start_theta1_rad is not None else self._setup_theta1
        self.path = ParallelPath(params, start)
        self._crank = _CrankFromEncoder(params, self.path)
        self.features = FeatureStream()
        self.acceleration = AccelerationCurrent(motor)
        self.statistics = CurrentStatistics()
        self.detector = SwitchDetector(self.model.lstm.streamer(), self.path, self.model.compensation, params)
        self._inputs = len(self.model.lstm.inputs)  # a prefix of FEATURES
        self.contact_theta1_rad: float | None = None
        self.contact_t: float | None = None
        """The (delayed) time of the MS surge, the first contact."""
        self._line: ForceLine | None = None
        self._enveloping: EnvelopingForce | None = None
        self._turned_in = False
        """Whether the wrap the switch began is believed: at once in case 3; in case 2 once
        the distal has turned in by :data:`TURN_IN_RAD`."""
        self._moving_force_n = 0.0
        """The estimate at the latest tick the motor moved (see :meth:`update`)."""

    def update(self, reading: DriverReading) -> Estimate:
        """One tick (see the module's docs). While the motor stands the self-locking screw
        holds the nut: a load it holds is at least what the present current would drive
        (the screw cannot be driven back), and without motion it has not changed, so the
        estimate is the larger of the current's and the one the motor last moved at.
        """
        feat = self.features.update(reading)
        estimate = self._estimate(reading, feat, feat.filtered.current_a - self.acceleration.update(reading))
        if abs(reading.velocity_rad_s) > STANDING_RAD_S:  # the whole filter window moved
            self._moving_force_n = estimate.force_n
        elif estimate.force_n < self._moving_force_n:
            return Estimate(estimate.t, self._moving_force_n, estimate.mode, estimate.theta1_rad)
        return estimate

    def _estimate(self, reading: DriverReading, feat: Features, load_a: float) -> Estimate:
        """The tick's estimate from its current (the module's docs); ``load_a`` is the
        filtered current less the rotor's acceleration current, the load's share.
        """
        f = feat.filtered
        # a switch not yet believed may be a pinch's: the statistics still watch for its contact
        if self.contact_theta1_rad is None and not self._turned_in and self.statistics.update(f.t, f.current_a):
            self.contact_theta1_rad, self.contact_t = self.path.theta1(f.encoder_rad), f.t
        if self.detector.switch is None:
            self.detector.update(f.t, feat.values[: self._inputs], f.encoder_rad, self.contact_t)
        switch = self.detector.switch
        if switch is not None:
            ta = self._crank.theta_a(f.encoder_rad)
            if self._enveloping is None:  # the switch's tick
                try:
                    self._enveloping = EnvelopingForce(
                        switch.theta1_rad, self.setup.gap_m, ta, self.params, self.motor, friction=self.setup.friction
                    )
                except ParameterError:  # the geometry rules the switch out: stay parallel
                    self.detector.rejected, self.detector.switch = switch, None
        if self._enveloping is not None and not self._turned_in:
            self._turned_in = self._enveloping.case == 3 or self._enveloping.distal_angle_rad(ta) >= TURN_IN_RAD
        if self._enveloping is not None and self._turned_in:
            assert switch is not None
            force = self._enveloping.force_n(ta, load_a)
            return Estimate(reading.t, force, mode="enveloping", theta1_rad=switch.theta1_rad)
        theta1 = self.path.theta1(f.encoder_rad)
        if self.contact_theta1_rad is None:
            return Estimate(reading.t, 0.0, mode="parallel", theta1_rad=theta1)
        # parallel: the statics at the present θ1 (a compliant object lets the pads close on),
        # the pads sliding on along the object's face with the set-up's friction
        self._line = force_line_near(self._line, theta1, self.params, self.motor, self.setup.friction)
        if self._enveloping is None:
            force = self._line.force_n(load_a)
        else:  # a switch not yet believed: the first contact creeps, with its own friction
            force = self._line.frictionless_n(load_a) * self._enveloping.creep_factor
        return Estimate(reading.t, force, mode="parallel", theta1_rad=theta1)

    def current_for_force(self, force_n: float) -> float:
        """The model's current for ``force_n`` at the set-up's θ1 (parallel mode, the pads
        sliding on with the set-up's friction).
        """
        frictionless_n = force_n / self._setup_line.friction_factor
        return max(0.0, model_current_for_force(self._setup_theta1, frictionless_n, self.params, self.motor))

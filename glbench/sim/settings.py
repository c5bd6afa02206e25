"""Engine settings in one place, each with the reason for its value.

The settings of one fidelity are a frozen dataclass; :class:`~glbench.sim.world.World`
applies them. Several are modelling choices (inflated inertia, a mass floor on the small
linkage parts, solver iterations); ``glbench validate`` runs a convergence study that
shows how much the figures move when they change.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Literal

from glbench.errors import ParameterError

__all__ = [
    "FIDELITIES",
    "LINKAGE_SETTINGS",
    "STOP_ROWS",
    "TRANSMISSION_SETTINGS",
    "Fidelity",
    "SimSettings",
    "StopRows",
    "settings_for",
]

Fidelity = Literal["linkage", "transmission"]
FIDELITIES: tuple[Fidelity, ...] = ("linkage", "transmission")
StopRows = Literal["bullet", "held"]
STOP_ROWS: tuple[StopRows, ...] = ("bullet", "held")


@dataclass(frozen=True)
class SimSettings:
    """PyBullet engine settings and the modelling choices that go with them."""

    fidelity: Fidelity = "linkage"
    """Which GL-Robot these settings are for: a robot of the other fidelity refuses a
    world built with them (:class:`~glbench.sim.gl_robot.GLRobotBody`)."""
    timestep_s: float = 1.0e-3
    """1 ms: the control rate of the driver (1 kHz) and a step at which the loop
    constraints converge (at 1/240 s they drift by millimetres)."""
    solver_iterations: int = 500
    """Sequential-impulse iterations per step. The loop constraints' residual falls
    roughly as 1/iterations^1.5 (0.58 mm at 100, 0.23 mm at 200 without the mass floor
    below, 0.06 mm at 200 with it, at 300 N per finger). Below ~500 the solve of loops,
    stops, contacts and the position-held nut together is not converged at 200 N grips:
    contacts drop out for single steps and the self-locking screw ratchets the grip up
    (a 200 N current-limit pinch at θ1 = 60° ends at 308 N with 300 iterations, 204 N
    with 500). Enveloping holds and stall-set grips still move at twice this
    (``tests/test_fidelity_agreement.py``'s convergence study; the CHANGELOG)."""
    solver_residual_threshold: float = 1.0e-12
    """Never stop the iterations early: the default 1e-7 ends them before the loops close."""
    erp: float = 0.8
    """Global error reduction: the only one that acts on multibody point-to-point
    constraints (their own erp has no effect). 0.8 halves the residual drift of 0.2."""
    split_impulse: bool = False
    """Split impulse is not applied to multibodies: joint-limit violations were never
    corrected with it on."""
    gravity_m_s2: float = 9.81
    """Standard gravity."""
    inertia_inflation: float = 50.0
    """Rotational inertia of every robot link ×50: the millimetre-sized linkage parts
    have ~1e-8 kg·m², which the solver cannot converge against 100 N loads (drift
    3.1 mm at ×1, 0.32 mm at ×30, 0.32 mm at ×100). Below ×50 a pinch whose pads' friction
    holds chatters: at ×30 the distal's force on the sliding posts (μ = 0.5, 100 N set at
    θ1 = 50°) ran a 5-step cycle between 10 and 193 N, at ×40 it swung by 48 N; from ×50
    it holds at 75.5 N, 0.708 of the frictionless force, friction at its cone's edge.
    ×100 holds it too, but sent the pick's grip on the 40° cylinder to 958 N (81 N at
    ×50)."""
    link_mass_floor_kg: float = 0.05
    """Links lighter than 50 g (rocker 1.9 g, rods 6.3 g, bar 9 g, crank 14 g) are made
    50 g, which conditions the constraint solve (drift 0.32 → 0.06 mm at 300 N). It
    adds at most 0.5 N of weight per link against grasp forces of 50–300 N."""
    max_joint_velocity_rad_s: float = 1.0e5
    """PyBullet clamps joint speeds at 100 rad/s by default, which silently cut loads."""
    loop_drift_tolerance_m: float = 1.0e-3
    """A loop constraint open by more than this marks the trial invalid."""
    penetration_tolerance_m: float = 3.0e-3
    """A contact deeper than this marks the trial invalid (tunnelling)."""
    scene_radius_m: float = 3.0
    """A body farther than this from the origin has left the scene: invalid."""
    nut_max_force_n: float = 2.0e4
    """What the lead screw's nut can push before it yields: the static axial capacity
    of a Tr8×1 bronze nut (≈ 20 kN); above the 6.5 kN the motor's peak torque makes."""
    nut_position_gain: float = 1.0
    """PyBullet's POSITION_CONTROL gain on the nut (1 removes the nut's lag behind the
    motor in one step: the screw is rigid)."""
    nut_force_filter_s: float = 3.0e-3
    """Time constant of the nut force the motor feels. The solver's force on a
    position-held nut jumps from step to step; the thread and bearings (a Tr8 nut:
    ~2e8 N/m axially, against the motor's reflected inertia J·(2π/p)² ≈ 2000 kg) pass
    it on with a ~3 ms lag: 2π·√(2000/2e8) = 20 ms period, low-passed well below it."""
    drive_stiffness_nm_per_rad: float = 5.0e3
    """Fidelity transmission: the screw and rods as a spring on the crank angle; 20 N·m
    of crank torque then lags 4 mrad (0.23°)."""
    drive_damping_nm_s_per_rad: float = 4.5
    """About critical for that stiffness: 2·√(5e3 · 1e-3)."""
    stop_stiffness_nm_per_rad: float = 200.0
    """Penalty stiffness of the stop that is not a joint limit at each fidelity: at
    ``linkage`` the θ2 ∈ [0°, 90°] range (stable at 1 ms with the inflated inertia,
    k·dt²/I ≈ 0.1; a 3 N·m reaction sinks 0.9°), at ``transmission`` the parallelogram
    stop θ1 + θ2 ≥ α_parallel (5e3 there, see TRANSMISSION_SETTINGS)."""
    stop_damping_nm_s_per_rad: float = 2.0
    """Damping of that stop (about critical for the intermediate's inflated inertia)."""
    stop_rows: StopRows = "bullet"
    """How the joint-limit stops that a grasp loads act: the distal's θ3 stop, and at
    ``linkage`` the parallelogram stop (:class:`glbench.sim.gl_robot.HeldStops`).
    ``bullet``: Bullet's limit rows as they are. In this Bullet a limit's row acts only
    while the joint is past the limit (inside the range its target ignores the joint's
    speed), so a loaded stop that its error correction lifts just clear lets go, and the
    load drives the joint through it again: the contact force swings from step to step
    (``glbench validate``'s swing). ``held``: the limit follows a joint that rests on its
    stop, so that the row keeps acting. ``linkage`` keeps ``bullet``: there ``held`` does
    not steady the closed chain's friction pinch, and its ×50 inertia does (the
    CHANGELOG); ``transmission`` holds its stops (``TRANSMISSION_SETTINGS``)."""

    def __post_init__(self) -> None:
        for name in ("timestep_s", "inertia_inflation", "loop_drift_tolerance_m", "penetration_tolerance_m"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise ParameterError(name, f"must be a finite number > 0, got {value!r}")
        if self.timestep_s > 0.01:
            raise ParameterError("timestep_s", f"must be <= 0.01 s, got {self.timestep_s!r}")
        if not 1 <= self.solver_iterations <= 10000:
            raise ParameterError("solver_iterations", f"must be in [1, 10000], got {self.solver_iterations!r}")
        if self.stop_rows not in STOP_ROWS:
            raise ParameterError("stop_rows", f"must be one of {', '.join(STOP_ROWS)}, got {self.stop_rows!r}")
        if self.fidelity not in FIDELITIES:
            raise ParameterError("fidelity", f"must be one of {', '.join(FIDELITIES)}, got {self.fidelity!r}")
        if not 0.0 < self.erp <= 1.0:
            raise ParameterError("erp", f"must be in (0, 1], got {self.erp!r}")

    def with_(self, **changes: object) -> SimSettings:
        """A copy with ``changes`` (for convergence studies)."""
        return replace(self, **changes)  # type: ignore[arg-type]


LINKAGE_SETTINGS = SimSettings()
"""Fidelity ``linkage``: the closed chains, at the settings above."""

TRANSMISSION_SETTINGS = SimSettings(
    fidelity="transmission",
    timestep_s=5.0e-4,
    solver_iterations=50,
    inertia_inflation=100.0,
    stop_stiffness_nm_per_rad=5.0e3,
    stop_damping_nm_s_per_rad=4.5,
    stop_rows="held",
)
"""Fidelity ``transmission``: serial chains without loops converge in far fewer
iterations; the drive train and the parallelogram stop are explicit springs of
5e3 N·m/rad, which need the intermediate's and distal's rotational inertia ×100 and a
0.5 ms step to stay stable (×10 at 0.25 ms oscillated apart within 40 ms; ×100 at 1 ms
tunnelled into the fixture within 56 ms). The driver runs at that rate too. The
distals' θ3 stops are held (``stop_rows``): with Bullet's lapsing rows a pinch whose
pads slide on a face with friction stuck part of the way and gave through the stop
instead, so its grip left the statics at the friction cone's edge (the closed chain's)
by −1 to +62 % at the stop and grew up to 54 % in the hold with the nut standing."""


def settings_for(fidelity: str) -> SimSettings:
    """The default settings of a fidelity."""
    if fidelity == "linkage":
        return LINKAGE_SETTINGS
    if fidelity == "transmission":
        return TRANSMISSION_SETTINGS
    raise ParameterError("fidelity", f"must be one of {', '.join(FIDELITIES)}, got {fidelity!r}")

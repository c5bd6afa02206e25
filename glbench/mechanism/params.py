"""GL-Robot's parameters: every dimension and constant of the mechanism, with its unit
and its source.

Frames. Each finger is modelled in its own plane, the *finger frame*: origin at the
proximal joint O1, axis ``u`` pointing away from the gripper's centreline (outward), axis
``v`` along the approach direction (away from the palm). Angles are measured from ``u``
counter-clockwise (from ``u`` towards ``v``), so that every phalanx angle *grows* as the
finger closes. θ1 is absolute (the paper's θ1 "measured from the x-axis"); θ2 and θ3
are relative (intermediate to proximal, distal to intermediate), as Eq. 19 uses them.

Sources. "paper" means the GL-Robot paper (section and equation given); "designed"
means the paper does not give the value and glbench chose it so that the paper's
envelope is met by the model (see ``assets/gl_robot/README.md`` for the reasoning and
``glbench mechanism`` for the figures it yields).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any, Literal

from glbench.errors import ParameterError

__all__ = ["DEFAULT_PARAMS", "GRASP_MODES", "GLRobotParams", "GraspMode"]

_DEG = math.pi / 180.0

GraspMode = Literal["none", "parallel", "enveloping"]
"""A grasp's mode: no contact, parallel (the distal phalanges only) or enveloping (a
proximal or intermediate contact: the mechanism has switched)."""
GRASP_MODES: tuple[GraspMode, ...] = ("none", "parallel", "enveloping")

PHALANX_NAMES = ("proximal", "intermediate", "distal")
"""The phalanges of a finger, base to tip; link, joint and contact names use them."""


@dataclass(frozen=True)
class GLRobotParams:
    """Every dimension [m], angle [rad] and constant of one GL-Robot (two identical
    fingers, mirrored about the centreline, driven by one lead-screw nut).

    Points are given in the finger frame (see the module docstring).
    """

    # --- phalanges (designed; the paper gives no lengths) ---------------------------
    l1_m: float = 0.075
    """Proximal phalanx, O1 to O2. Designed: sets the opening, 2·(d + l1·cos20° − w)."""
    l2_m: float = 0.045
    """Intermediate phalanx, O2 to O3. Designed."""
    l3_m: float = 0.040
    """Distal phalanx, O3 to the fingertip P. Designed."""
    pad_offset_m: float = 0.0095
    """Distance from a phalanx's joint line to its contact face, along the inner
    normal. Designed: with ``palm_half_width_m`` it leaves a 1.0 mm gap between the
    distal pads at θ1 = 90° (the parallel-mode closing limit), below the 1.85 mm coin."""
    palm_half_width_m: float = 0.010
    """Distance from the gripper centreline to the proximal joint O1. Designed."""
    phalanx_width_m: float = 0.020
    """Extent of every phalanx along the joint axis [m]. Designed."""

    # --- joint ranges (paper, section II, Fig. 3) -----------------------------------
    theta1_min_rad: float = 20.0 * _DEG
    """Proximal joint, fully open. Paper: "rotation range between 20° and 110°"."""
    theta1_max_rad: float = 110.0 * _DEG
    """Proximal joint, fully closed. Paper, section II."""
    theta2_min_rad: float = 0.0
    """Intermediate joint lower stop. Paper: "θ2 located at [0°, 90°]"."""
    theta2_max_rad: float = 90.0 * _DEG
    """Intermediate joint upper stop. Paper, section II."""
    theta3_min_rad: float = 0.0
    """Distal joint stop: the distal phalanx rests straight on the intermediate
    (paper: "default intersection angle 180°")."""
    theta3_max_rad: float = 80.0 * _DEG
    """Distal joint upper stop. Designed."""
    alpha_parallel_rad: float = 90.0 * _DEG
    """Absolute orientation of the intermediate (and, with θ3 = 0, the distal) phalanx
    while the parallelogram stop holds it: the parallel mode (paper, section II-A).
    90° makes the distal pads of the two fingers parallel."""

    # --- actuation linkage: crank O_a–B, coupler B–C, lever C on the distal ---------
    crank_pivot_u_m: float = -0.004
    """O_a (the paper's A, at L1a, ε from F = O1), u coordinate. Designed."""
    crank_pivot_v_m: float = 0.0
    """O_a, v coordinate. Designed."""
    crank_length_m: float = 0.078
    """La, O_a to B. Designed: close to l1, so that the crank turns almost with the
    proximal phalanx (X1 ≈ 0.95): the "double four-linkage" of section II-A."""
    coupler_length_m: float = 0.057
    """Lb, B to C. Designed: runs behind the intermediate phalanx to the distal lever."""
    distal_lever_m: float = 0.0085
    """L3C, O3 to C, on the distal phalanx (Eq. 6). Designed."""
    distal_lever_angle_rad: float = 124.0 * _DEG
    """γ, the angle from D→P to D→C (Eq. 6: C = D + L3C·dir(α − γ)). Designed."""
    crank_branch: int = -1
    """Which of the two circle intersections B is: +1 when (C − O_a) × (B − O_a) > 0."""

    # --- parallelogram that holds the intermediate phalanx in parallel mode ---------
    parallelogram_offset_u_m: float = 0.0
    """O_p − O1 (= H − O2), u component: the bar O_p–H is parallel and equal to the
    proximal phalanx, so the rocker plate at O2 keeps its orientation. Designed."""
    parallelogram_offset_v_m: float = -0.010
    """O_p − O1, v component. Designed."""

    # --- torsion springs at O2 and O3 (paper, section II-A) -------------------------
    spring_stiffness_nm_per_rad: float = 0.019 / _DEG
    """Each torsion spring: paper, 0.019 N·m/deg = 1.0886 N·m/rad (two per finger,
    0.038 N·m/deg in total)."""
    theta2_free_rad: float = -20.0 * _DEG
    """Neutral angle of the O2 spring: 20° of wind-up at θ2 = 0 gives a preload of
    0.38 N·m, which holds the intermediate on its stop against gravity and inertia
    (paper: "The preloading of the torsional spring can prevent any undesired
    motions"). Designed."""
    theta3_free_rad: float = -20.0 * _DEG
    """Neutral angle of the O3 spring; 0.38 N·m preload at θ3 = 0. Designed."""

    # --- drive: motor, lead screw, nut, rods (paper, section II-A) ------------------
    motor_nominal_torque_nm: float = 1.2
    """Paper: EYOU-proServo brushless actuator, nominal torque 1.2 N·m."""
    motor_peak_torque_nm: float = 3.6
    """Peak (short-time) torque: 3× nominal, the usual rating of a brushless servo
    drive. Designed (the paper gives only the nominal torque)."""
    lead_screw_pitch_m: float = 0.001
    """Paper: lead screw with a 1 mm pitch (single start, so lead = pitch)."""
    lead_screw_diameter_m: float = 0.008
    """Nominal diameter of the Tr8x1 screw. Designed (pitch diameter = d − pitch/2)."""
    lead_screw_friction: float = 0.10
    """Thread friction coefficient, steel screw in a bronze nut, lubricated (the usual
    handbook range is 0.08–0.12). Designed. With the Tr flank half-angle of 15° the
    friction angle (5.9°) exceeds the lead angle (2.4°): not back-drivable."""
    lead_screw_flank_half_angle_rad: float = 15.0 * _DEG
    """ISO 2904 trapezoidal thread: 30° included angle."""
    nut_pin_u_m: float = 0.025
    """u coordinate (finger frame) of the rod's pin on the nut. The nut is a yoke that
    slides along the centreline (v direction); its pins sit 35 mm either side of it so
    that the rods stay within 11° of the slide. Designed."""
    rod_length_m: float = 0.050
    """Connecting rod, nut pin N to crank pin R. Designed."""
    crank_rod_arm_m: float = 0.03774
    """O_a to R on the crank (a bell crank with B). Designed: sets the output torque.
    Per finger τa = (F_nut/2)·ds/dθa with F_nut = 2π·η·τ_motor/pitch = 2183 N at the
    nominal 1.2 N·m (η = 0.289); ds/dθa peaks at ≈ 38.3 mm/rad with this arm, so the
    largest τa is 41.76 N·m, the paper's "maximum output torque" (section II-A)."""
    crank_rod_arm_angle_rad: float = -45.0 * _DEG
    """Angle from O_a→B to O_a→R. Designed: the arm is square to the slide at θa = 45°,
    the middle of the crank's 7°–103° travel."""
    nut_branch: int = -1
    """Which slider-crank solution the nut takes: −1, the nut pin below R."""

    # --- material (paper, section IV-A: "Aluminum is used") -------------------------
    density_kg_m3: float = 2700.0
    """Aluminium 6061, 2.70 g/cm³ (datasheet)."""

    def __post_init__(self) -> None:
        from glbench.mechanism.validation import validate_params

        validate_params(self)

    # --- derived quantities ---------------------------------------------------------
    @property
    def l1a_m(self) -> float:
        """L1a: distance from O1 (the paper's F) to the crank pivot O_a (Eq. 8)."""
        return math.hypot(self.crank_pivot_u_m, self.crank_pivot_v_m)

    @property
    def epsilon_rad(self) -> float:
        """ε: angle of F→A (O1→O_a) from the u axis (Eq. 8)."""
        return math.atan2(self.crank_pivot_v_m, self.crank_pivot_u_m)

    @property
    def lead_screw_angles(self) -> tuple[float, float, float]:
        """(pitch radius r = d2/2 [m], lead angle λ [rad], friction angle ρ' [rad]) of the
        screw: λ = atan(p / (π d2)) with d2 = d − p/2, and ρ' = atan(μ / cos β).
        """
        d2 = self.lead_screw_diameter_m - 0.5 * self.lead_screw_pitch_m
        lead = math.atan(self.lead_screw_pitch_m / (math.pi * d2))
        rho = math.atan(self.lead_screw_friction / math.cos(self.lead_screw_flank_half_angle_rad))
        return 0.5 * d2, lead, rho

    @property
    def lead_screw_efficiency(self) -> float:
        """Forward efficiency of the lead screw, η = tan λ / tan(λ + ρ')."""
        _, lead, rho = self.lead_screw_angles
        return math.tan(lead) / math.tan(lead + rho)

    @property
    def lead_screw_back_drivable(self) -> bool:
        """True when the lead angle exceeds the friction angle (the nut could drive
        the screw). GL-Robot's is not (paper: "non-back-drivability").
        """
        _, lead, rho = self.lead_screw_angles
        return lead > rho

    def replace(self, **changes: Any) -> GLRobotParams:
        """A copy with ``changes`` applied (validated like any new instance)."""
        known = {f.name for f in fields(self)}
        for name in changes:
            if name not in known:
                raise ParameterError(name, "unknown GLRobotParams field")
        values = {f.name: getattr(self, f.name) for f in fields(self)}
        values.update(changes)
        return GLRobotParams(**values)

    def to_dict(self) -> dict[str, float | int]:
        """Plain-data form (SI units), for reports and the URDF's provenance."""
        return {f.name: getattr(self, f.name) for f in fields(self)}


DEFAULT_PARAMS = GLRobotParams()
"""The GL-Robot that glbench ships (``assets/gl_robot``)."""

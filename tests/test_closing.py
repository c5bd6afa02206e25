"""Quasi-static closing: the three contact-order cases of section II-C."""

import numpy as np
import pytest

from glbench.errors import KinematicsError, ParameterError
from glbench.mechanism.closing import Circle, Polygon, close_on, engaged_stops, grasp_statics
from glbench.mechanism.workspace import pad_faces, parallel_gap
from tests.conftest import DEG


def _tip_height(params, theta1):
    faces = pad_faces(params, theta1, params.alpha_parallel_rad - theta1, 0.0)
    return float(faces.end[2, 1])


def test_case1_thin_object_at_the_fingertips_stays_parallel(params):
    top = _tip_height(params, 60 * DEG)
    box = Polygon.rectangle(0.06, 0.02, 0.0, top - 0.025)
    r = close_on(params, box)
    assert (r.case, r.mode) == (1, "parallel")
    assert r.phalanges_in_contact == (False, False, True)
    t1, t2, t3 = r.theta_rad
    assert t1 + t2 + t3 == pytest.approx(params.alpha_parallel_rad)  # distal orientation kept
    assert float(parallel_gap(params, t1)) == pytest.approx(0.06, abs=1e-6)
    s = grasp_statics(params, r, 15.0)
    assert s.forces_n[2] > 0 and np.all(s.stop_reactions_nm > 0)


def test_case2_intermediate_first_then_distal_turns(params):
    # a disc high between the intermediate phalanges, above the proximal ones
    r = close_on(params, Circle(0.0, 0.085, 0.042))
    assert r.case == 2 and r.mode == "enveloping"
    assert r.phalanges_in_contact == (False, True, True)
    t1, t2, t3 = r.theta_rad
    assert t1 == pytest.approx(r.switch_theta1_rad)
    assert t1 + t2 == pytest.approx(params.alpha_parallel_rad)  # θ1, θ2 held at the switch
    assert t3 > 0.0


def test_case3_proximal_first_then_the_finger_curls(params):
    r = close_on(params, Circle(0.0, 0.07, 0.03))
    assert r.case == 3 and r.mode == "enveloping"
    assert r.contacts[0].phalanx == 1
    assert r.theta_rad[0] == pytest.approx(r.switch_theta1_rad)
    assert sum(r.phalanges_in_contact) >= 2


def test_bigger_discs_switch_earlier(params):
    """At a fixed centre height, a larger disc stops the finger at a smaller θ1."""
    angles = []
    for radius in (0.030, 0.035, 0.040, 0.045):
        r = close_on(params, Circle(0.0, 0.085, radius))
        assert r.mode == "enveloping"
        angles.append(r.switch_theta1_rad)
    assert np.all(np.diff(angles) < 0)


def test_no_object_closes_to_the_parallel_limit(params):
    r = close_on(params, Circle(0.0, 0.5, 0.01))
    assert r.case == 0 and r.mode == "none" and r.contacts == ()
    assert r.theta_rad[0] == pytest.approx(params.alpha_parallel_rad - params.theta2_min_rad)


def test_object_overlapping_the_open_hand_is_an_error(params):
    with pytest.raises(KinematicsError, match="overlaps"):
        close_on(params, Circle(0.0, 0.04, 0.06))


def test_bad_shapes_name_the_field():
    with pytest.raises(ParameterError, match="radius_m"):
        Circle(0.0, 0.0, -1.0)
    with pytest.raises(ParameterError, match="vertices"):
        Polygon(((0.0, 0.0), (1.0, 1.0), (2.0, 0.0)))  # clockwise


def test_engaged_stops(params):
    assert engaged_stops(params, (0.5, params.alpha_parallel_rad - 0.5, 0.0)) == ("parallelogram", "theta3_min")
    assert engaged_stops(params, (0.5, 1.2, 0.3)) == ()


def test_contact_order_maps_invert(params):
    """θa ↔ (θ1, θ2, θ3) for each case: parallel path, θ3 with θ1 and θ2 held, and the
    case-3 spring-equilibrium path with θ1 held."""
    from glbench.mechanism.closing import case3_joints, case3_joints_from_actuator
    from glbench.mechanism.kinematics import crank_angle, parallel_joints, parallel_theta1_from_actuator

    t1 = 40 * DEG
    ta = float(crank_angle(params, t1, *parallel_joints(params, t1)))
    assert float(parallel_theta1_from_actuator(params, ta)) == pytest.approx(t1, abs=1e-12)
    from glbench.mechanism.statics import transmission_ic

    k = params.spring_stiffness_nm_per_rad
    # the distal joint leaves its stop first ...
    q = case3_joints(params, t1, 8.0)
    assert q[1] == pytest.approx(params.alpha_parallel_rad - t1) and 0.0 < q[2] < params.theta3_max_rad
    assert transmission_ic(params, *q)[2] * 8.0 == pytest.approx(k * (q[2] - params.theta3_free_rad), rel=1e-9)
    # ... then, with the distal on its upper stop, the intermediate turns off the rocker
    q = case3_joints(params, t1, 40.0)
    assert q[1] > params.alpha_parallel_rad - t1 and q[2] == pytest.approx(params.theta3_max_rad)
    assert transmission_ic(params, *q)[1] * 40.0 == pytest.approx(k * (q[1] - params.theta2_free_rad), rel=1e-9)
    for tau in (8.0, 40.0):
        q = case3_joints(params, t1, tau)
        back = case3_joints_from_actuator(params, t1, float(crank_angle(params, *q)))
        assert back == pytest.approx(q, abs=1e-8)
    with pytest.raises(KinematicsError):
        case3_joints_from_actuator(params, t1, ta - 0.5)


def test_engaged_stops_knows_the_upper_stops(params):
    t1 = 0.5
    assert engaged_stops(params, (t1, params.theta2_max_rad, params.theta3_max_rad)) == ("theta2_max", "theta3_max")
    assert engaged_stops(params, (t1, params.alpha_parallel_rad - t1, params.theta3_max_rad)) == (
        "parallelogram",
        "theta3_max",
    )


@pytest.mark.parametrize(
    ("contacts", "theta3"),
    [((1,), "max"), ((1,), "free"), ((1, 3), "free"), ((1, 3), "max"), ((1, 2), "max")],
    ids=["proximal-curled", "proximal-balanced", "proximal-distal", "proximal-distal-curled", "proximal-interm-curled"],
)
def test_case3_grasps_have_their_statics(params, contacts, theta3):
    """Case-3 grasps (the proximal phalanx first) whose distal joint curled onto its upper
    stop, or whose joints balance their springs off their stops, are statically
    determinate: grasp_statics gives their contact forces instead of raising. With the
    proximal phalanx alone it is the paper's deletion with the rocker's stop engaged."""
    from glbench.mechanism.closing import ClosingResult, Contact
    from glbench.mechanism.kinematics import crank_angle
    from glbench.mechanism.statics import Stop, constrained_contact_forces

    t1 = 45 * DEG
    t3 = params.theta3_max_rad if theta3 == "max" else 30 * DEG
    t2 = params.alpha_parallel_rad - t1 if 2 not in contacts else params.alpha_parallel_rad - t1 + 5 * DEG
    theta = (t1, t2, t3)
    arms = {1: 0.6 * params.l1_m, 2: 0.5 * params.l2_m, 3: 0.5 * params.l3_m}
    result = ClosingResult(
        3,
        "enveloping",
        t1,
        theta,
        float(crank_angle(params, *theta)),
        tuple(Contact(i, arms[i], (0.0, 0.0)) for i in contacts),
    )
    out = grasp_statics(params, result, 20.0)
    f = out.forces_n
    assert all(f[i - 1] != 0.0 for i in contacts) and all(f[i - 1] == 0.0 for i in (1, 2, 3) if i not in contacts)
    if contacts == (1,):
        k = np.array([arms[1], 0.0, 0.0])
        held = (Stop.PARALLELOGRAM, Stop.THETA3_MAX if theta3 == "max" else Stop.THETA3_HELD)
        ref = constrained_contact_forces(params, 20.0, *theta, k, (True, False, False), held)
        assert f[0] == pytest.approx(float(ref.forces_n[0]), rel=1e-12)

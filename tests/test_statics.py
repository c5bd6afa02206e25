"""Statics (Eqs. 13–35): T two ways, virtual power, equilibrium, fewer-than-full contacts."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from glbench.errors import SingularConfigurationError
from glbench.mechanism import statics as S
from glbench.mechanism.kinematics import crank_angle, parallel_joints, phalanx_points
from glbench.mechanism.workspace import pad_faces
from tests.conftest import DEG, parallel_samples, random_configurations


def _arms(params, n, rng):
    lengths = np.array([params.l1_m, params.l2_m, params.l3_m])
    return rng.uniform(0.1, 0.95, (n, 3)) * lengths


def test_transmission_by_instant_centres_equals_loop_closure_derivative(params):
    q = random_configurations(params, 2000, seed=11)
    assert len(q) >= 1000
    x_ic = S.transmission_ic(params, q[:, 0], q[:, 1], q[:, 2])
    x_fd = S.transmission_numeric(params, q[:, 0], q[:, 1], q[:, 2])
    rel = np.abs(x_ic - x_fd) / np.maximum(np.abs(x_fd), 1e-3)
    assert rel.max() <= 1e-6
    # both of the paper's cases occur in the workspace: L_a ≥ L_ic (i = 3) and L_a < L_ic (i = 1, 2)
    _, o3, _, c = phalanx_points(params, q[:, 0], q[:, 1], q[:, 2])
    assert np.all(np.linalg.norm(c - o3, axis=-1) <= params.crank_length_m)
    assert np.all(np.linalg.norm(c, axis=-1) > params.crank_length_m)


@settings(max_examples=300, deadline=None)
@given(
    t1=st.floats(20 * DEG, 110 * DEG),
    t2=st.floats(0.0, 90 * DEG),
    t3=st.floats(0.0, 80 * DEG),
)
def test_transmission_property(params, t1, t2, t3):
    if t1 + t2 < params.alpha_parallel_rad or not np.isfinite(crank_angle(params, t1, t2, t3, strict=False)):
        return
    x_ic = S.transmission_ic(params, t1, t2, t3)
    x_fd = S.transmission_numeric(params, t1, t2, t3)
    assert np.all(np.abs(x_ic - x_fd) <= 1e-6 * np.maximum(np.abs(x_fd), 1e-3))


def test_virtual_power_balance(params):
    rng = np.random.default_rng(13)
    q = random_configurations(params, 500, seed=13)
    k = _arms(params, len(q), rng)
    tau_a = rng.uniform(-40.0, 40.0, len(q))
    qdot = rng.normal(size=(len(q), 3))
    f = S.contact_forces(params, tau_a, q[:, 0], q[:, 1], q[:, 2], k)
    jac = S.jacobian(params, q[:, 1], q[:, 2], k)
    tm = S.transmission_matrix(params, q[:, 0], q[:, 1], q[:, 2])
    tau2, tau3 = S.spring_torques(params, q[:, 1], q[:, 2])
    t = np.stack([tau_a, tau2, tau3], axis=-1)
    omega = np.einsum("nij,nj->ni", tm, qdot)
    v = np.einsum("nij,nj->ni", jac, qdot)
    tau = S.joint_torques(params, tau_a, q[:, 0], q[:, 1], q[:, 2])
    p_in = np.sum(t * omega, axis=-1)
    p_contact = np.sum(f * v, axis=-1)
    p_joint = np.sum(tau * qdot, axis=-1)
    scale = np.abs(t).sum(axis=-1) * np.abs(omega).sum(axis=-1)
    assert np.max(np.abs(p_in - p_contact) / scale) < 1e-12
    assert np.max(np.abs(p_in - p_joint) / scale) < 1e-12


def test_eq34_puts_every_phalanx_in_moment_equilibrium(params):
    """Moments of the contact forces about each joint, from the contact points' geometry
    (not from Eq. 19), balance the joint torques of Eq. 32."""
    rng = np.random.default_rng(17)
    q = random_configurations(params, 300, seed=17)
    k = _arms(params, len(q), rng)
    tau_a = rng.uniform(1.0, 40.0, len(q))
    f = S.contact_forces(params, tau_a, q[:, 0], q[:, 1], q[:, 2], k)
    faces = pad_faces(params, q[:, 0], q[:, 1], q[:, 2])
    tau = S.joint_torques(params, tau_a, q[:, 0], q[:, 1], q[:, 2])
    for i in range(3):  # joint O_i carries the phalanges i..3 beyond it
        moment = np.zeros(len(q))
        for j in range(i, 3):
            point = faces.start[:, j] + k[:, j, None] * faces.direction[:, j]  # on the pad face
            r = point - faces.joint[:, i]
            force = f[:, j, None] * faces.normal[:, j]
            moment += r[:, 0] * force[:, 1] - r[:, 1] * force[:, 0]
        assert np.allclose(moment, tau[:, i], rtol=1e-10, atol=1e-10)
    arms = S.contact_moment_arms(params, q[:, 0], q[:, 1], q[:, 2], k)
    assert np.allclose(arms, np.swapaxes(S.jacobian(params, q[:, 1], q[:, 2], k), -1, -2), atol=1e-15)


@pytest.mark.parametrize("missing", [0, 1, 2])
def test_fewer_than_full_contacts_match_the_full_model(params, missing):
    """Where the full model gives f_i = 0, deleting row and column i gives the same forces."""
    rng = np.random.default_rng(19 + missing)
    q = random_configurations(params, 200, seed=19 + missing)
    k = _arms(params, len(q), rng)
    f0 = S.contact_forces(params, 0.0, q[:, 0], q[:, 1], q[:, 2], k)
    f1 = S.contact_forces(params, 1.0, q[:, 0], q[:, 1], q[:, 2], k)
    gain = f1[:, missing] - f0[:, missing]
    ok = np.abs(gain) > 1e-6
    tau_star = -f0[ok, missing] / gain[ok]  # F is affine in τa: the τa where f_missing = 0
    full = S.contact_forces(params, tau_star, q[ok, 0], q[ok, 1], q[ok, 2], k[ok])
    mask = [i != missing for i in range(3)]
    reduced = S.contact_forces(params, tau_star, q[ok, 0], q[ok, 1], q[ok, 2], k[ok], mask)
    assert np.allclose(full[:, missing], 0.0, atol=1e-8)
    assert np.allclose(reduced, full, rtol=1e-9, atol=1e-8)
    assert np.all(reduced[:, missing] == 0.0)


def test_zero_contact_arm_is_singular_unless_that_phalanx_is_out_of_contact(params):
    k = np.array([0.03, 0.0, 0.02])
    q = (50 * DEG, 60 * DEG, 10 * DEG)
    with pytest.raises(SingularConfigurationError, match="k2"):
        S.contact_forces(params, 10.0, *q, k)
    f = S.contact_forces(params, 10.0, *q, k, (True, False, True))
    assert np.all(np.isfinite(f)) and f[1] == 0.0
    with pytest.raises(SingularConfigurationError, match="no phalanx"):
        S.contact_forces(params, 10.0, *q, k, (False, False, False))


def test_constrained_statics_without_stops_is_eq34(params):
    rng = np.random.default_rng(23)
    q = random_configurations(params, 100, seed=23)
    k = _arms(params, len(q), rng)
    full = S.contact_forces(params, 12.0, q[:, 0], q[:, 1], q[:, 2], k)
    con = S.constrained_contact_forces(params, 12.0, q[:, 0], q[:, 1], q[:, 2], k, (True, True, True))
    assert np.allclose(con.forces_n, full, rtol=1e-10)


def test_parallel_pinch_force_is_the_power_balance_along_the_parallel_path(params):
    """f3 from the stopped model equals virtual work along the path, computed by finite
    differences of the loop closure, the springs' energy and the contact point."""
    k3 = 0.5 * params.l3_m
    tau_a = 15.0
    h = 1e-6
    kk = params.spring_stiffness_nm_per_rad
    for t1 in parallel_samples(params, 12)[1:-1]:

        def state(x):
            t2, t3 = parallel_joints(params, x)
            faces = pad_faces(params, x, t2, t3)
            point = faces.start[2] + k3 * faces.direction[2]
            energy = 0.5 * kk * ((t2 - params.theta2_free_rad) ** 2 + (t3 - params.theta3_free_rad) ** 2)
            return crank_angle(params, x, t2, t3), energy, point, faces.normal[2]

        ta_p, e_p, c_p, _ = state(t1 + h)
        ta_m, e_m, c_m, _ = state(t1 - h)
        _, _, _, n3 = state(t1)
        work_in = tau_a * (ta_p - ta_m) / (2 * h) - (e_p - e_m) / (2 * h)
        v_contact = float(np.dot((c_p - c_m) / (2 * h), n3))
        t2, t3 = parallel_joints(params, t1)
        r = S.constrained_contact_forces(
            params, tau_a, t1, t2, t3, np.array([0.0, 0.0, k3]), (False, False, True), ("parallelogram", "theta3_min")
        )
        assert r.forces_n[2] == pytest.approx(work_in / v_contact, rel=1e-6)
        assert np.all(r.stop_reactions_nm > 0)  # the pinch stays parallel


def test_statics_mismatch_is_reported(params):
    with pytest.raises(SingularConfigurationError, match="not determined"):
        S.constrained_contact_forces(params, 1.0, 0.6, 0.9, 0.0, np.array([0.0, 0.0, 0.02]), (False, False, True))


def test_scalar_fast_path_equals_the_vectorised_model(params):
    from glbench.mechanism.kinematics import nut_velocity_ratio
    from glbench.mechanism.scalar import crank_and_transmission, nut_ratio

    q = random_configurations(params, 300, seed=47)
    ta = crank_angle(params, q[:, 0], q[:, 1], q[:, 2])
    x = S.transmission_ic(params, q[:, 0], q[:, 1], q[:, 2])
    for i in range(len(q)):
        a, x1, x2, x3 = crank_and_transmission(params, *q[i])
        assert a == pytest.approx(ta[i], abs=1e-12)
        assert (x1, x2, x3) == pytest.approx(tuple(x[i]), rel=1e-10, abs=1e-12)
        assert nut_ratio(params, a) == pytest.approx(float(nut_velocity_ratio(params, a)), rel=1e-12)


def test_the_scalar_table_is_numpys_interp_to_the_bit():
    from glbench.mechanism.scalar import LinearTable

    rng = np.random.default_rng(3)
    xs = np.sort(rng.uniform(-1.0, 2.0, 801))
    ys = np.cumsum(rng.uniform(0.0, 1.0, 801))
    table = LinearTable(xs.tolist(), ys.tolist())
    # inside, on the nodes, at and beyond both ends
    queries = [*rng.uniform(-1.5, 2.5, 5000).tolist(), *xs[:50].tolist(), float(xs[0]), float(xs[-1])]
    for x in queries:
        assert table(x) == float(np.interp(x, xs, ys))
    with pytest.raises(ValueError, match="increase"):
        LinearTable([0.0, 1.0, 1.0], [0.0, 1.0, 2.0])


def test_the_tangential_jacobian_is_the_pad_points_velocity_along_its_phalanx(params):
    """J_t[j, i]: the velocity along phalanx j of its pad point (k_j along it, the pad
    offset out along its inner normal) per unit θ̇_i, by finite differences of the
    forward kinematics."""
    rng = np.random.default_rng(5)
    q = random_configurations(params, 50, seed=5)
    k = _arms(params, len(q), rng)
    jt = S.tangential_jacobian(params, q[:, 0], q[:, 1], q[:, 2], k)

    def pad_points(qq):
        o2, o3, _, _ = phalanx_points(params, qq[:, 0], qq[:, 1], qq[:, 2])
        joints = (np.zeros_like(o2), o2, o3)
        out = []
        for j, angle in enumerate((qq[:, 0], qq[:, 0] + qq[:, 1], qq[:, 0] + qq[:, 1] + qq[:, 2])):
            d = np.stack([np.cos(angle), np.sin(angle)], axis=-1)
            n = np.stack([-np.sin(angle), np.cos(angle)], axis=-1)
            out.append(joints[j] + k[:, j, None] * d + params.pad_offset_m * n)
        return out

    h = 1e-6
    for i in range(3):
        e = np.zeros(3)
        e[i] = h
        plus, minus = pad_points(q + e), pad_points(q - e)
        for j in range(3):
            angle = q[:, : j + 1].sum(axis=1)
            d = np.stack([np.cos(angle), np.sin(angle)], axis=-1)
            # the pad point moves with its phalanx: hold k_j fixed in the moving frame
            velocity = np.sum((plus[j] - minus[j]) / (2 * h) * d, axis=-1)
            np.testing.assert_allclose(jt[:, j, i], velocity if i <= j else 0.0, atol=1e-7)


def test_friction_at_the_limit_of_its_cone_enters_the_power_balance(params):
    """With friction μ·s, the virtual power of the normal and friction forces along the
    allowed motions equals that of the joint torques; with none it is Eq. 34's statics to
    the bit, and friction against the motion lowers the normal force."""
    t1 = parallel_samples(params, 20)
    q = np.stack([t1, params.alpha_parallel_rad - t1], axis=-1)
    k = np.tile([0.0, 0.03, 0.5 * params.l3_m], (len(q), 1))
    stops = (S.Stop.PARALLELOGRAM,)
    mask = (False, True, True)
    t3 = np.full(len(q), 10.0 * DEG)
    base = S.constrained_contact_forces(params, 8.0, q[:, 0], q[:, 1], t3, k, mask, stops)
    same = S.constrained_contact_forces(params, 8.0, q[:, 0], q[:, 1], t3, k, mask, stops, np.zeros(3))
    np.testing.assert_array_equal(base.forces_n, same.forces_n)
    mu = np.array([0.0, 0.5, -0.5])
    fric = S.constrained_contact_forces(params, 8.0, q[:, 0], q[:, 1], t3, k, mask, stops, mu)
    jac = S.jacobian(params, q[:, 1], t3, k) + mu[None, :, None] * S.tangential_jacobian(
        params, q[:, 0], q[:, 1], t3, k
    )
    tau = S.joint_torques(params, 8.0, q[:, 0], q[:, 1], t3)
    for motion in ([1.0, -1.0, 0.0], [0.0, 0.0, 1.0]):
        v = jac @ np.array(motion)
        np.testing.assert_allclose(np.sum(fric.forces_n * v, axis=-1), tau @ np.array(motion), rtol=1e-10, atol=1e-10)
    assert not np.allclose(fric.forces_n, base.forces_n)

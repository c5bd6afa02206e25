"""The MS-LSTM: its features, the dataset generator, training (deterministic), the
compensation surface, the model file and its errors."""

from __future__ import annotations

import dataclasses
import hashlib
import math
import pickle

import numpy as np
import pytest
import torch

from glbench.bench.dataset import BLOCK, PINCHES, SENSOR, SequenceSpec, generate, plan_sequences
from glbench.driver import DriverReading
from glbench.driver.motor import DEFAULT_MOTOR, MotorParams
from glbench.errors import ParameterError
from glbench.mechanism import DEFAULT_PARAMS as P
from glbench.sensing.base import GraspSetup
from glbench.sensing.data import load_dataset
from glbench.sensing.features import FeatureStream, batch_features
from glbench.sensing.ms import ParallelPath
from glbench.sensing.ms_lstm import MSLSTMModel, load_model, proximal_arm, save_model
from glbench.sensing.switch import Compensation, SwitchDetector
from glbench.sensing.train import TrainConfig, detect, sequence_features, train


@pytest.fixture(scope="module")
def tiny_set(tmp_path_factory):
    """Four closings on two cylinders at two speeds and two parallel pinches (a block, the
    force sensor), saved and read back."""
    plan = plan_sequences(["cylinder_switch_36deg", "cylinder_switch_54deg"], [55.0, 75.0], 1, seed=7)
    plan += [SequenceSpec(BLOCK, 65.0, 11), SequenceSpec(SENSOR, 78.0, 12)]
    path = tmp_path_factory.mktemp("data") / "tiny.parquet"
    generate(plan).save(path)
    return load_dataset(path)


def test_streaming_features_equal_the_batch_form():
    rng = np.random.default_rng(1)
    t = np.arange(400) * 5e-4
    current = np.round(0.25 + 0.5 * (t > 0.1) + rng.normal(0.0, 0.03, t.size), 2)
    encoder = np.cumsum(np.full(t.size, 0.003))
    stream = FeatureStream()
    streamed = [
        stream.update(DriverReading(float(a), float(b), float(c), 0.0))
        for a, b, c in zip(t, current, encoder, strict=True)
    ]
    batch = batch_features(t, current, encoder)
    assert [f.filtered.current_a for f in streamed] == batch["current_a"].tolist()
    assert [f.derivative_a_s for f in streamed] == batch["derivative_a_s"].tolist()
    assert [f.filtered.encoder_rad for f in streamed] == batch["encoder_rad"].tolist()


def test_the_dataset_labels_the_switch_and_not_the_pinch(tiny_set):
    assert len(tiny_set) == 6
    for i, facts in enumerate(tiny_set.sequences):
        label = tiny_set.sequence(i)["label"]
        if facts["object"] in PINCHES:
            assert facts["true_switch_theta1_rad"] is None and label.sum() == 0
        else:
            model_deg = float(facts["object"].split("_")[-1].removesuffix("deg"))
            # the true switch near the model's angle (placement is randomised by ±0.5 mm)
            assert math.degrees(facts["true_switch_theta1_rad"]) == pytest.approx(model_deg, abs=1.5)
            first = int(np.argmax(label))
            assert label[:first].sum() == 0 and label[first:].all()  # one switch, held


def test_the_dataset_is_reproducible_from_its_seed(tiny_set):
    plan = plan_sequences(["cylinder_switch_36deg", "cylinder_switch_54deg"], [55.0, 75.0], 1, seed=7)[:1]
    again = generate(plan)
    first = tiny_set.sequence(0)
    assert np.array_equal(again.sequence(0)["current_a"], first["current_a"])
    assert again.sequences[0] == tiny_set.sequences[0]


def test_a_dataset_is_parquet_with_the_traces_driver_columns(tiny_set, tmp_path):
    from glbench.columnar import DRIVER_COLUMNS, read_parquet

    tiny_set.save(tmp_path / "again.parquet")
    columns, facts = read_parquet(tmp_path / "again.parquet")
    assert list(columns) == [*DRIVER_COLUMNS, "sequence", "label"]
    assert facts["sequences"] == tiny_set.sequences and facts["meta"]["format"] == 2
    assert load_dataset(tmp_path / "again.parquet").digest() == tiny_set.digest()  # read back exactly
    tiny_set.save(tmp_path / "twice.parquet")
    assert (tmp_path / "twice.parquet").read_bytes() == (tmp_path / "again.parquet").read_bytes()  # no timestamp


def test_bad_dataset_plans_are_refused():
    with pytest.raises(ParameterError, match="speeds_rpm"):
        plan_sequences(["cylinder_switch_30deg"], [5.0], 1, 0)
    with pytest.raises(ParameterError, match="per_object"):
        plan_sequences(["cylinder_switch_30deg"], [60.0], 0, 0)


def test_an_unreadable_dataset_names_the_file(tmp_path):
    bad = tmp_path / "x.parquet"
    bad.write_bytes(b"not a zip")
    with pytest.raises(ParameterError, match=r"x\.parquet"):
        load_dataset(bad)


def _file_hash(path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def test_training_is_deterministic_from_its_seed(tiny_set, tmp_path):
    config = TrainConfig(hidden=4, epochs=2, batch=2, seed=3)
    paths = []
    for name in ("a.pt", "b.pt"):
        r = train(tiny_set, tiny_set, config)
        paths.append(tmp_path / name)
        save_model(paths[-1], MSLSTMModel(r.model, r.compensation, {"metrics": r.metrics}))
    assert _file_hash(paths[0]) == _file_hash(paths[1])
    other = train(tiny_set, tiny_set, TrainConfig(hidden=4, epochs=2, batch=2, seed=4))
    assert not torch.equal(other.model.lstm.weight_ih_l0, r.model.lstm.weight_ih_l0)


def test_the_detector_streams_the_labels_the_whole_sequence_gives(tiny_set):
    torch.manual_seed(0)
    r = train(tiny_set, tiny_set, TrainConfig(hidden=4, epochs=1, batch=2))
    seq = sequence_features(tiny_set)[0]
    with torch.no_grad():
        whole = (r.model(torch.from_numpy(seq.x).float()[None]) > 0)[0].numpy()
    streamer = r.model.streamer()
    streamed = np.array([streamer.step(float(a), float(b)) > 0.0 for a, b in seq.x])
    assert np.array_equal(streamed, whole)
    det = detect(r.model, seq)
    dt = float(seq.t[-1] - seq.t[-2])
    runs = _runs(whole & (seq.t >= seq.t[0] + det.WARMUP_S), round(det.CONFIRM_S / dt))
    if det.switch is None:
        assert runs == []
    else:  # the switch is the first tick of the first run of enveloping labels long enough
        assert seq.t[runs[0]] == det.switch.t


def _runs(labels: np.ndarray, length: int) -> list[int]:
    """Starts of the runs of True at least ``length`` + 1 ticks long."""
    out, start = [], None
    for k, v in enumerate(labels):
        if v and start is None:
            start = k
        if not v:
            start = None
        if start is not None and k - start >= length and (not out or out[-1] != start):
            out.append(start)
    return out


def test_the_compensation_fit_recovers_a_surface():
    rng = np.random.default_rng(0)
    speed = rng.uniform(50.0, 80.0, 300)
    size = rng.uniform(0.06, 0.12, 300)
    truth = 0.01 + 2e-4 * (speed - 65.0) + 1e-6 * (speed - 65.0) ** 2 + 30.0 * (size - 0.09) ** 2
    c = Compensation.fit(speed, size, truth)
    for v, s in ((55.0, 0.07), (75.0, 0.11), (65.0, 0.09)):
        expect = 0.01 + 2e-4 * (v - 65.0) + 1e-6 * (v - 65.0) ** 2 + 30.0 * (s - 0.09) ** 2
        assert c.deviation_rad(v, s) == pytest.approx(expect, abs=1e-9)
    # clamped to the fit's range: no quartic blow-up far outside it
    assert c.deviation_rad(600.0, 0.5) == pytest.approx(c.deviation_rad(c.speed_range_rpm[1], c.size_range_m[1]))
    assert Compensation.from_dict(c.to_dict()) == c
    with pytest.raises(ParameterError, match="compensation"):
        Compensation.from_dict({"coefficients": [0.0] * 15})
    with pytest.raises(ParameterError, match="compensation set"):
        Compensation.fit(speed[:0], size[:0], truth[:0])


class _LabelsFrom:
    """A stand-in for the LSTM's streaming cell: enveloping from ``t_on`` [s] on (the
    tick's time is its first feature)."""

    def __init__(self, t_on: float) -> None:
        self.t_on = t_on

    def reset(self) -> None:
        pass

    def step(self, t: float, *_: float) -> float:
        return 1.0 if t >= self.t_on else -1.0


@pytest.mark.parametrize("sees_contact", [True, False])
def test_a_switch_confirmed_after_the_close_slowed_is_judged_at_its_approach_speed(sees_contact):
    # a force-feedback close: 65 rpm until the contact at 1.0 s, then a quarter of it as
    # the parallel estimate rises; the LSTM confirms the switch only at 1.3 s
    compensation = Compensation(65.0, 10.0, 0.09, 0.01, (0.0,) * 15, (50.0, 80.0), (0.0, 1.0))
    detector = SwitchDetector(_LabelsFrom(1.3), ParallelPath(P, math.radians(40.0)), compensation, P)  # type: ignore[arg-type]
    fast = 65.0 * 2.0 * math.pi / 60.0  # [rad/s] of the motor
    dt, encoder = 5e-4, 0.0
    for k in range(3000):
        t = k * dt
        encoder += dt * (fast if t < 1.0 else 0.25 * fast)
        contact_t = 1.0 if sees_contact and t >= 1.0 else None
        detector.update(t, (t, 0.0), encoder, contact_t)
    if sees_contact:
        assert detector.switch is not None and detector.rejected is None
        assert detector.switch.approach_speed_rpm == pytest.approx(65.0, rel=1e-3)
        assert detector.switch.speed_rpm == pytest.approx(16.25, rel=1e-3)  # what the compensation reads
    else:  # without the contact, only the slowed speed is known: outside the 50–80 rpm domain
        assert detector.switch is None and detector.rejected is not None
        assert detector.rejected.approach_speed_rpm == pytest.approx(16.25, rel=1e-3)


def test_the_proximal_arm_of_a_cylinder():
    """A proximal-first cylinder touches the proximal pad where the closing model says."""
    from glbench.mechanism.closing import (
        Circle,
        _contacts,  # the model's own contact arm
        first_contact,
    )
    from glbench.objects.family import placement

    for deg in (30, 32, 34):  # the graded cylinders placed for case 3
        radius = placement(deg).radius_m
        circle = Circle(0.0, placement(deg).center_height_m, radius)
        case, theta1 = first_contact(P, circle)
        assert case == 3
        contact = _contacts(P, circle.in_finger_frame(P), (theta1, P.alpha_parallel_rad - theta1, 0.0), (1,))[0]
        assert proximal_arm(P, theta1, radius) == pytest.approx(contact.arm_m, abs=1e-4)


def test_the_enveloping_force_is_the_models_wrap_on_every_graded_cylinder():
    """The estimator's enveloping force at the model's closed wrap, with the current that
    gives τa there, is the model's summed contact force (grasp_statics) on each graded
    cylinder, case 2 (intermediate and distal) and case 3 (proximal and distal) alike."""
    from glbench.mechanism.closing import Circle, close_on, grasp_statics
    from glbench.mechanism.drive import actuator_torque
    from glbench.mechanism.kinematics import crank_angle
    from glbench.objects.family import placement
    from glbench.sensing.ms_lstm import EnvelopingForce

    for deg in (30, 36, 40, 45, 50, 55, 60):
        where = placement(deg)
        wrap = close_on(P, Circle(0.0, where.center_height_m, where.radius_m))
        t1 = where.switch_theta1_rad
        at_switch = float(crank_angle(P, t1, P.alpha_parallel_rad - t1, 0.0))
        enveloping = EnvelopingForce(t1, 2.0 * where.radius_m, at_switch)
        assert enveloping.case == where.case
        for tau_a in (10.0, 20.0):  # the first phalanx and the distal pressing (case 2: over 5 %)
            forces = grasp_statics(P, wrap, tau_a).forces_n
            first = 1 if where.case == 2 else 0
            assert forces[1 - first] == 0.0 and forces[first] > 0.0 and forces[2] >= 0.0
            assert where.case == 3 or forces[2] > 0.05 * forces.sum()
            gain = float(actuator_torque(P, 1.0, wrap.theta_a_rad))
            current = (tau_a / gain + DEFAULT_MOTOR.coulomb_friction_nm) / DEFAULT_MOTOR.torque_constant_nm_per_a
            assert enveloping.force_n(wrap.theta_a_rad, current) == pytest.approx(forces.sum(), rel=0.02), (deg, tau_a)


@pytest.fixture(scope="module")
def model_file(tiny_set, tmp_path_factory):
    r = train(tiny_set, tiny_set, TrainConfig(hidden=4, epochs=1, batch=2))
    path = tmp_path_factory.mktemp("model") / "m.pt"
    save_model(path, MSLSTMModel(r.model, r.compensation, {"note": "test"}))
    return path


def test_a_case_2_switch_is_believed_once_the_distal_turns_in_and_a_pinch_never_is():
    """At a graded cylinder's switch and at a block pinch of the same width the geometry
    is the same (the set-up's width spans the upright intermediate pads): the wrap turns
    the distal in past TURN_IN_RAD, with half of it again to spare, before it reaches the
    cylinder; the pinch, where the crank stops, leaves it on its stop."""
    from glbench.mechanism.closing import Circle, close_on
    from glbench.mechanism.kinematics import crank_angle
    from glbench.objects.family import placement
    from glbench.sensing.ms_lstm import TURN_IN_RAD, EnvelopingForce

    for deg in (36, 45, 60):
        where = placement(deg)
        t1 = where.switch_theta1_rad
        at_switch = float(crank_angle(P, t1, P.alpha_parallel_rad - t1, 0.0))
        enveloping = EnvelopingForce(t1, 2.0 * where.radius_m, at_switch)
        assert enveloping.case == 2
        assert enveloping.distal_angle_rad(at_switch) == pytest.approx(0.0, abs=1e-6)  # the pinch: stalled here
        wrap = close_on(P, Circle(0.0, where.center_height_m, where.radius_m))
        turned = enveloping.distal_angle_rad(wrap.theta_a_rad)  # the table: 64 crank angles
        assert 1.5 * TURN_IN_RAD < turned == pytest.approx(wrap.theta_rad[2], abs=math.radians(0.2))


def test_the_model_file_round_trips(model_file):
    m = load_model(model_file)
    assert m.lstm.hidden == 4 and m.meta == {"note": "test"}
    again = load_model(model_file)
    assert torch.equal(again.lstm.head.weight, m.lstm.head.weight)


def _payload(path):
    return torch.load(path, weights_only=True)


@pytest.mark.parametrize(
    ("mutate", "match"),
    [
        (lambda p: p.write_bytes(b"\x00" * 100), "not a readable glbench model file"),
        (lambda p: p.write_bytes(p.read_bytes()[:200]), "not a readable glbench model file"),
        (lambda p: torch.save({**_payload(p), "kind": "other"}, p), "kind 'other'"),
        (lambda p: torch.save({**_payload(p), "format": 99}, p), "format 99"),
        (lambda p: torch.save({**_payload(p), "hidden": 8}, p), "does not fit a 8-unit LSTM"),
        (lambda p: torch.save({**_payload(p), "compensation": {"coefficients": [1.0]}}, p), "compensation"),
        (lambda p: torch.save([1, 2, 3], p), "not a model record"),
        (lambda p: p.write_bytes(pickle.dumps(ParameterError("x", "y"))), "not a readable glbench model file"),
    ],
    ids=["zeros", "truncated", "kind", "format", "hidden", "compensation", "list", "pickled-object"],
)
@pytest.mark.filterwarnings("ignore:Detected pickle protocol")
def test_a_corrupt_or_mismatched_model_file_is_a_clear_error(model_file, tmp_path, mutate, match):
    path = tmp_path / "bad.pt"
    path.write_bytes(model_file.read_bytes())
    mutate(path)
    with pytest.raises(ParameterError, match=match) as info:
        load_model(path)
    assert "bad.pt" in str(info.value)


def test_a_missing_model_file_says_how_to_make_one(tmp_path):
    with pytest.raises(ParameterError, match="glbench sensing train"):
        load_model(tmp_path / "none.pt")


def test_non_finite_weights_are_refused(model_file, tmp_path):
    payload = _payload(model_file)
    payload["state_dict"]["head.bias"] = torch.tensor([math.nan])
    path = tmp_path / "nan.pt"
    torch.save(payload, path)
    with pytest.raises(ParameterError, match="non-finite"):
        load_model(path)


def _flip_a_tensor_byte(path):
    """Flip one byte inside a weight tensor's data, where it lies in the file (torch
    stores tensor data uncompressed and does not check it)."""
    raw = bytearray(path.read_bytes())
    weights = _payload(path)["state_dict"]["lstm.weight_ih_l0"].reshape(-1)[:4].numpy().tobytes()
    at = bytes(raw).find(weights)
    assert at > 0
    raw[at + 2] ^= 0x10
    path.write_bytes(bytes(raw))


@pytest.mark.parametrize(
    ("mutate", "match"),
    [
        (_flip_a_tensor_byte, "do not match their SHA-256"),
        (lambda p: p.write_text("a model, as text\n" * 20), "not a readable glbench model file"),
        (lambda p: p.write_bytes(p.read_bytes()[: len(p.read_bytes()) // 2]), "not a readable glbench model file"),
        (lambda p: torch.save({**_payload(p), "meta": {"note": "edited"}}, p), "do not match their SHA-256"),
    ],
    ids=["flipped-tensor-byte", "text", "half", "edited-meta"],
)
def test_a_model_file_is_checked_against_its_sha256(model_file, tmp_path, mutate, match, capsys):
    from glbench.cli import main

    path = tmp_path / "bad.pt"
    path.write_bytes(model_file.read_bytes())
    load_model(path)  # intact, it loads
    mutate(path)
    with pytest.raises(ParameterError, match=match):
        load_model(path)
    out = tmp_path / "run"
    assert main(["run", "squeeze-quick", "--model", str(path), "--out", str(out)]) == 2
    captured = capsys.readouterr()
    assert captured.err.count("\n") == 1 and "bad.pt" in captured.err and match in captured.err
    assert captured.out == ""  # refused before the run says anything
    assert not out.exists()  # refused before any work


def test_the_wrap_s_friction_opposes_each_pad_s_slide_and_lowers_the_force():
    """With the set-up's friction, each contact's friction dissipates along the slide
    FRICTION_SLIP names (μ·s·v > 0), and the summed force at the same current is lower
    than the frictionless one, by about 1/(1 + μ·cot θ1) where the first phalanx alone
    presses (its pad creeps along the rocker plate's arc)."""
    from glbench.mechanism.kinematics import crank_angle
    from glbench.mechanism.statics import tangential_jacobian
    from glbench.objects.family import placement
    from glbench.sensing.ms_lstm import FRICTION_SLIP, EnvelopingForce

    for deg in (36, 45, 54):
        where = placement(deg)
        t1 = where.switch_theta1_rad
        at_switch = float(crank_angle(P, t1, P.alpha_parallel_rad - t1, 0.0))
        dry = EnvelopingForce(t1, 2.0 * where.radius_m, at_switch)
        wet = EnvelopingForce(t1, 2.0 * where.radius_m, at_switch, friction=0.5)
        theta2 = P.alpha_parallel_rad - t1
        mu = EnvelopingForce._friction(P, np.full(3, t1), np.full(3, theta2), np.radians([2.0, 8.0, 14.0]),
                                       np.array([[0.0, 0.03, 0.01]] * 3), 2, 0.5)  # fmt: skip
        jt = tangential_jacobian(P, t1, theta2, np.radians([2.0, 8.0, 14.0]), [0.0, 0.03, 0.01])
        assert np.all(mu[:, 1] * (jt[:, 1, :] @ np.array(FRICTION_SLIP["first"])) > 0.0)
        assert np.all(mu[:, 2] * (jt[:, 2, :] @ np.array(FRICTION_SLIP["distal"])) > 0.0)
        ta = at_switch + 0.3 * (wet.theta_a[-1] - at_switch)
        for current in (1.5, 2.5, 3.5):
            assert wet.force_n(ta, current) < dry.force_n(ta, current)
        a_dry, b_dry = dry._turning[0][0], dry._turning[1][0]
        a_wet, b_wet = wet._turning[0][0], wet._turning[1][0]
        assert b_wet / b_dry == pytest.approx(1.0 / (1.0 + 0.5 / math.tan(t1)), rel=0.02), deg
        assert a_wet != a_dry
    for bad in (-0.1, math.nan):
        with pytest.raises(ParameterError, match=r"setup\.friction"):
            EnvelopingForce(t1, 2.0 * where.radius_m, at_switch, friction=bad)
        with pytest.raises(ParameterError, match=r"setup\.friction"):
            GraspSetup(0.1, None, bad)


def test_before_the_turn_in_the_first_contact_creeps_with_its_friction():
    """A case-2 switch not yet believed reads the parallel statics times the creep
    factor: the wrap's statics with the distal off the object, with the set-up's
    friction over without it. On the parallel path the first contact creeps on as θ1
    closes, at tangential over normal speed cot θ1, so friction at its cone's edge
    leaves 1/(1 + μ·cot θ1) of the force; frictionless, all of it."""
    from glbench.mechanism.kinematics import crank_angle
    from glbench.objects.family import placement
    from glbench.sensing.ms_lstm import EnvelopingForce

    for deg in (36, 45, 60):
        where = placement(deg)
        t1 = where.switch_theta1_rad
        at_switch = float(crank_angle(P, t1, P.alpha_parallel_rad - t1, 0.0))
        assert EnvelopingForce(t1, 2.0 * where.radius_m, at_switch).creep_factor == 1.0
        for mu in (0.3, 0.5, 0.9):
            creeping = EnvelopingForce(t1, 2.0 * where.radius_m, at_switch, friction=mu)
            assert creeping.creep_factor == pytest.approx(1.0 / (1.0 + mu / math.tan(t1)), rel=1e-6)


def test_a_pinch_s_pads_slide_on_with_their_friction_at_the_edge_of_its_cone():
    """The parallel statics with the face's friction: the pads slide along the face as θ1
    closes on, so every force, the springs' share and the drive's, is the frictionless
    one over 1 + μ·cot θ1; the estimator's line and its current for a force follow."""
    from glbench.mechanism.envelope import parallel_force
    from glbench.mechanism.workspace import parallel_gap
    from glbench.sensing.model import ForceLine
    from glbench.sensing.ms_lstm import MSLSTMEstimator

    for deg in (40.0, 50.0, 60.0):
        t1 = math.radians(deg)
        assert parallel_force(P, t1, 0.0) > 0.0  # the springs' share
        for mu in (0.3, 0.9):
            factor = 1.0 / (1.0 + mu / math.tan(t1))
            for tau in (0.0, 1.0, 12.0):
                assert parallel_force(P, t1, tau, friction=mu) == pytest.approx(factor * parallel_force(P, t1, tau))
            line, frictionless = ForceLine(t1, friction=mu), ForceLine(t1)
            assert line.friction_factor == pytest.approx(factor)
            assert line.force_n(2.0) == pytest.approx(factor * frictionless.force_n(2.0))
            assert line.frictionless_n(2.0) == frictionless.force_n(2.0)
            setup = GraspSetup(float(parallel_gap(P, t1)), friction=mu)
            told, untold = MSLSTMEstimator(setup), MSLSTMEstimator(GraspSetup(setup.gap_m))
            current = told.current_for_force(100.0)
            assert current > untold.current_for_force(100.0)
            assert line.force_n(current) == pytest.approx(100.0, rel=1e-3)
        assert ForceLine(t1, friction=0.0).friction_factor == 1.0


def test_while_the_motor_stands_the_estimate_holds_what_it_last_moved_at():
    """A pinch closes at 60 rpm, its current surging at contact; the motor then stops
    and its current falls back into the self-locking screw's band. The screw holds the
    nut, so the load is at least what the present current would drive and has not
    changed without motion: the estimate holds the one the motor last moved at, and
    follows the current only where it reads more."""
    from glbench.mechanism.workspace import parallel_gap
    from glbench.sensing.ms_lstm import STANDING_RAD_S, MSLSTMEstimator

    t1 = math.radians(50.0)
    # the hold rule alone: a rotor of no inertia to speak of, whose sudden stop hands the screw
    # no momentum (the acceleration current is the next test's)
    motor = dataclasses.replace(DEFAULT_MOTOR, rotor_inertia_kg_m2=1e-30)
    est = MSLSTMEstimator(GraspSetup(float(parallel_gap(P, t1)), t1 - math.radians(1.5)), motor=motor)
    speed, dt = 2.0 * math.pi, 5e-4

    def tick(i: int, current_a: float, moving: bool) -> float:
        encoder = speed * min(i, 2400) * dt  # it stops turning at 1.2 s
        reading = DriverReading(i * dt, current_a, encoder, speed if moving else 0.0)
        return est.update(reading).force_n

    for i in range(2000):  # free closing, then the contact's surge to 1.2 A
        tick(i, 0.25 + 0.01 * (i % 3), True)
    for i in range(2000, 2400):
        moved = tick(i, 1.2, True)
    assert moved > 20.0  # a parallel contact, estimated
    for i in range(2400, 2600):  # stopped: the current falls to 1.0 A
        assert tick(i, 1.0, False) == moved  # the current alone reads less now
    assert STANDING_RAD_S < speed
    for i in range(2600, 2800):  # more current than it moved with: the load is at least that
        pressed = tick(i, 1.5, False)
    assert pressed > moved


def test_the_force_is_the_current_s_less_the_rotor_s_acceleration_current():
    """The current turns the rotor as well as the screw: a rotor slowing at α hands the
    screw J·α of its momentum on top of what the current drives, one speeding up takes
    J·α of it. The estimate reads the current less J·ω̇ / k_t, the encoder's speed
    change over the current filter's window: along the same encoder path, a current
    reads what that current plus J·α / k_t reads for a rotor without inertia while the
    motor slows at α, and what it less J·α / k_t reads while it speeds up."""
    from glbench.mechanism.workspace import parallel_gap
    from glbench.sensing.features import AccelerationCurrent
    from glbench.sensing.ms_lstm import MSLSTMEstimator

    t1 = math.radians(50.0)
    setup = GraspSetup(float(parallel_gap(P, t1)), t1 - math.radians(1.5))
    dt, speed, alpha = 5e-4, 2.0 * math.pi, 100.0  # [s], [rad/s], [rad/s²]
    amps = DEFAULT_MOTOR.rotor_inertia_kg_m2 * alpha / DEFAULT_MOTOR.torque_constant_nm_per_a
    inertialess = dataclasses.replace(DEFAULT_MOTOR, rotor_inertia_kg_m2=1e-30)

    def encoder(i: int, slope: float) -> float:  # the motor angle: a ramp in speed from 1.2 s
        ramp = max(0, i - 2400) * dt
        return speed * i * dt + 0.5 * slope * ramp * ramp

    accel = AccelerationCurrent(DEFAULT_MOTOR)
    for i in range(2400, 2440):  # slowing at α, once the window and a span before it have filled
        out = accel.update(DriverReading(i * dt, 1.0, encoder(i, -alpha), 0.0))
    assert out == pytest.approx(-amps, rel=1e-6)

    def run(slope: float, extra_a: float, motor: MotorParams) -> float:
        est, force = MSLSTMEstimator(setup, motor=motor), 0.0
        for i in range(2600):  # free closing, the contact's surge to 1.2 A, the speed ramping from 1.2 s
            w = speed + slope * max(0, i - 2400) * dt
            current = 0.25 + 0.01 * (i % 3) if i < 2000 else 1.2 + (extra_a if i >= 2400 else 0.0)
            force = est.update(DriverReading(i * dt, current, encoder(i, slope), w)).force_n
        return force

    steady = run(0.0, 0.0, DEFAULT_MOTOR)
    assert steady > 20.0  # a parallel contact, estimated
    assert steady == run(0.0, 0.0, inertialess)
    slowing, speeding = run(-alpha, 0.0, DEFAULT_MOTOR), run(alpha, 0.0, DEFAULT_MOTOR)
    assert slowing > run(-alpha, 0.0, inertialess) and speeding < run(alpha, 0.0, inertialess)
    assert slowing == pytest.approx(run(-alpha, amps, inertialess), rel=1e-6)
    assert speeding == pytest.approx(run(alpha, -amps, inertialess), rel=1e-6)

"""The object set: specs, generated files, rest on the table, mass and size, bad specs."""

from __future__ import annotations

import dataclasses
import math
import shutil
import tomllib
from pathlib import Path

import numpy as np
import pybullet as pb
import pytest
import trimesh

from glbench.errors import GLBenchError
from glbench.mechanism import DEFAULT_PARAMS
from glbench.mechanism.closing import Circle, first_contact
from glbench.objects import ObjectSpecError, object_set
from glbench.objects.build import HULL_MARGIN_M, MIN_CORE_M, build, margin_room_m, render_object, shrunk_hull
from glbench.objects.family import FAMILY_DEG, HELD_OUT_DEG
from glbench.objects.grasp import closing_interval
from glbench.objects.registry import ObjectSet, stale_objects
from glbench.objects.spec import URDF_COLLISION_MARGIN_M, GraspSpec, load_spec, parse_spec
from glbench.sim.objects import load_object
from glbench.sim.settings import settings_for
from glbench.sim.world import World

OBJECTS = object_set()
NAMES = OBJECTS.names()


def test_the_set_has_what_the_paper_and_ycb_need():
    ycb = set(OBJECTS.names("ycb"))
    for name in (
        "master_chef_can",
        "cracker_box",
        "mug",
        "bowl",
        "mustard_bottle",
        "banana",
        "foam_brick",
        "rubiks_cube",
        "tennis_ball",
        "softball",
        "phillips_screwdriver",
        "hammer",
        "adjustable_wrench",
        "scissors",
        "power_drill",
    ):
        assert name in ycb
    paper = set(OBJECTS.names("paper"))
    assert {"coin", "cube_125", "dumbbell_25kg", "dumbbell_30kg", "spectacles", "gamepad", "paper_sheet"} <= paper
    assert OBJECTS.spec("coin").size_m[2] == pytest.approx(0.00185)
    assert OBJECTS.spec("cube_125").size_m == pytest.approx((0.125, 0.125, 0.125))
    assert OBJECTS.spec("dumbbell_25kg").mass_kg == 25.0 and OBJECTS.spec("dumbbell_30kg").mass_kg == 30.0
    assert set(OBJECTS.names("fragile")) == {"egg", "thin_glass", "crisp"}
    assert all(OBJECTS.spec(n).fragile is not None for n in OBJECTS.names("fragile"))
    assert OBJECTS.names("compliant") == ["elastic_ring"]
    assert len(OBJECTS.names("family")) == 16 and len(OBJECTS.names("held_out")) == 15
    for name in NAMES:
        assert OBJECTS.spec(name).source.strip()


YCB_REFERENCE = tomllib.loads((Path(__file__).parent / "ycb_reference.toml").read_text())


def test_every_ycb_object_has_a_cited_mass_and_grasp_width():
    assert set(YCB_REFERENCE) == set(OBJECTS.names("ycb"))
    for name, ref in YCB_REFERENCE.items():
        built = OBJECTS.built(name)
        assert built.spec.mass_kg == pytest.approx(ref["mass_kg"], rel=0.05), name
        assert ref["mass_source"].strip()
        grasps = {g.name: g for g in built.spec.grasps}
        for grasp_name, width_m in ref.get("widths_m", {}).items():
            lo, hi = closing_interval(built, grasps[grasp_name], reach_m=0.2)
            assert hi - lo == pytest.approx(width_m, abs=2e-3), f"{name}/{grasp_name}: {(hi - lo) * 1e3:.1f} mm"
            assert ref["width_source"].strip()
        # the spec itself says where its figures come from
        assert "YCB" in built.spec.source and "cross-checked" in built.spec.source, name


def test_graded_cylinders_switch_where_their_specs_say_by_the_model():
    angles = []
    for category, expected in (("family", FAMILY_DEG), ("held_out", HELD_OUT_DEG)):
        got = []
        for name in OBJECTS.names(category):
            spec = OBJECTS.spec(name)
            assert spec.mode_switch is not None
            r = 0.5 * spec.size_m[0]
            circle = Circle(0.0, spec.mode_switch.center_height_m, r)
            case, theta1 = first_contact(DEFAULT_PARAMS, circle)  # type: ignore[misc]
            # the intermediate first (case 2) where a cylinder can fit that way, the proximal at 30°–34°
            assert case == (3 if spec.mode_switch.theta1_rad < math.radians(34.5) else 2)
            assert math.degrees(theta1) == pytest.approx(math.degrees(spec.mode_switch.theta1_rad), abs=0.01)
            got.append(round(math.degrees(spec.mode_switch.theta1_rad)))
        assert sorted(got) == list(expected)
        angles += got
    # disjoint train and held-out angles
    assert len(set(angles)) == 31


def test_committed_object_files_equal_a_fresh_generation():
    assert stale_objects() == []


@pytest.mark.parametrize("name", NAMES)
def test_object_is_watertight_with_its_spec_mass_and_size(name):
    built = OBJECTS.built(name)
    for body in built.bodies:
        assert body.visual.is_watertight
        assert all(p.is_watertight and p.is_convex for p in body.pieces)
    spec = built.spec
    size = built.bounds_m[1] - built.bounds_m[0]
    np.testing.assert_allclose(size, spec.size_m, rtol=0.01)
    assert sum(b.mass.mass_kg for b in built.bodies) == pytest.approx(spec.mass_kg, rel=1e-9)
    # the inertia tensor is a physical one (positive definite, triangle inequality)
    for b in built.bodies:
        ev = np.linalg.eigvalsh(b.mass.inertia_kg_m2)
        assert ev.min() > 0.0 and ev.max() <= ev.sum() - ev.max() + 1e-15


def _settle(name: str, rest: str, fidelity: str) -> None:
    spec = OBJECTS.spec(name)
    world = World(settings_for(fidelity), seed=0)
    try:
        obj = load_object(world, OBJECTS, name, (0.0, 0.0), rest_pose=rest)
        c = world.client
        mass = sum(pb.getDynamicsInfo(obj.body, link, physicsClientId=c)[0] for link in obj.links)
        assert mass == pytest.approx(spec.mass_kg, rel=0.01)
        # (the size is checked on the generated mesh: PyBullet's AABB of a compound whose
        # inertia it diagonalised is a box in the principal axes, up to √2 too large)
        positions = []
        steps = round(2.0 / world.settings.timestep_s)
        for i in range(steps):
            obj.before_step()
            world.step()
            if i >= steps - round(0.2 / world.settings.timestep_s):
                positions.append(np.array(obj.frame_pose()[0]))
        pos, orn = obj.frame_pose()
        v, w = pb.getBaseVelocity(obj.body, physicsClientId=c)
        assert np.linalg.norm(v) < 2e-3, f"{name} still moves at {np.linalg.norm(v) * 1e3:.2f} mm/s"
        assert np.linalg.norm(w) < 0.05
        jitter = np.ptp(np.asarray(positions), axis=0).max()
        assert jitter < 2e-4, f"{name} jitters by {jitter * 1e3:.3f} mm"
        # on the table (not through it), in the resting pose it was put in
        expect = spec.rest_pose(rest)
        rot = np.array(pb.getMatrixFromQuaternion(orn)).reshape(3, 3)
        lowest = min(
            float((np.asarray(b.visual.vertices) @ rot.T + pos)[:, 2].min()) for b in OBJECTS.built(name).bodies
        )
        assert -1.0e-3 < lowest < 1.5e-3, f"{name}'s lowest point is {lowest * 1e3:.2f} mm from the table"
        q_rest = pb.getQuaternionFromEuler(expect.rpy_rad)
        dot = abs(float(np.dot(orn, q_rest)))
        assert 2.0 * math.degrees(math.acos(min(1.0, dot))) < 3.0
    finally:
        world.close()


@pytest.mark.parametrize("name", NAMES)
def test_object_rests_on_the_table_within_2_s(name):
    for rest in OBJECTS.spec(name).rest_poses:
        _settle(name, rest.name, "transmission")


@pytest.mark.parametrize("name", ["mug", "bowl", "hammer", "coin", "paper_sheet", "elastic_ring", "crisp"])
def test_object_rests_at_the_linkage_settings_too(name):
    _settle(name, "upright", "linkage")


# --- bad specs ---------------------------------------------------------------------


def _good() -> dict:
    return tomllib.loads((OBJECTS.objects_dir / "rubiks_cube" / "spec.toml").read_text())


@pytest.mark.parametrize(
    ("change", "field"),
    [
        (lambda d: d.pop("mass_kg"), "mass_kg"),
        (lambda d: d.update(mass_kg=-0.2), "mass_kg"),
        (lambda d: d.update(friction="high"), "friction"),
        (lambda d: d.update(category="toy"), "category"),
        (lambda d: d.update(name="other"), "name"),
        (lambda d: d["parts"][0].update(kind="cone"), "parts[0].kind"),
        (lambda d: d["parts"][0].update(size_m=[0.05, -0.05, 0.05]), "parts[0].size_m"),
        (lambda d: d["grasps"][0].update(mode="pinch"), "grasps[0].mode"),
        (lambda d: d.pop("grasps"), "grasps"),
        (lambda d: d.update(compression={"stiffness_n_per_m": -1.0, "source": "s"}), "compression.stiffness_n_per_m"),
        (lambda d: d.update(compression={"stiffness_n_per_m": 1.0e4}), "compression.source"),
        (lambda d: d.update(fragile={"crush_force_n": 5.0, "source": "s", "stiffness_n_per_m": 1.0e4}),
         "fragile.stiffness_n_per_m"),
        (lambda d: d["grasps"][0].update(tilt_deg=50.0), "grasps[0].tilt_deg"),
        (lambda d: d["parts"].__setitem__(0, {"kind": "saddle", "length_m": 0.06, "width_m": 0.04,
                                              "thickness_m": 0.001}), "parts[0].rise_m"),
        (lambda d: d["grasps"][0].update(tilt_deg=20.0, tilt_free_deg=30.0), "grasps[0].tilt_free_deg"),
        (lambda d: d.update(tags=["weapon"]), "tags"),
        (lambda d: d.update(tags=["tool", "tool"]), "tags"),
    ],
)  # fmt: skip
def test_bad_spec_names_the_object_and_the_field(change, field):
    data = _good()
    change(data)
    with pytest.raises(ObjectSpecError) as e:
        parse_spec("rubiks_cube", data)
    assert e.value.name == "rubiks_cube" and e.value.field == field
    assert "rubiks_cube" in str(e.value) and field in str(e.value)


def test_spec_whose_parts_miss_its_size_is_refused():
    data = _good()
    data["size_m"] = [0.06, 0.057, 0.057]
    spec = parse_spec("rubiks_cube", data)
    with pytest.raises(ObjectSpecError, match="size_m"):
        build(spec, OBJECTS.objects_dir)


def _mesh_object(tmp_path: Path, mesh_text: str, file: str) -> ObjectSet:
    folder = tmp_path / "objects" / "scan"
    folder.mkdir(parents=True)
    (folder / "scan.obj").write_text(mesh_text)
    text = (OBJECTS.objects_dir / "rubiks_cube" / "spec.toml").read_text()
    text = text.replace('name = "rubiks_cube"', 'name = "scan"')
    head, _, tail = text.partition("[[parts]]")
    grasps = tail[tail.index("[[grasps]]") :]
    (folder / "spec.toml").write_text(f'{head}[[parts]]\nkind = "mesh"\nfile = "{file}"\n\n{grasps}')
    return ObjectSet(tmp_path / "objects")


def test_mesh_part_outside_objects_is_refused(tmp_path):
    objs = _mesh_object(tmp_path, "", "../../outside.obj")
    (tmp_path / "outside.obj").write_text("v 0 0 0\n")
    with pytest.raises(ObjectSpecError) as e:
        objs.built("scan")
    assert e.value.name == "scan" and e.value.field == "parts[0].file" and "inside" in str(e.value)


def test_non_watertight_mesh_is_refused(tmp_path):
    # a cube with one face missing
    cube = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
    faces = ["1 3 2", "1 4 3", "5 6 7", "5 7 8", "1 2 6", "1 6 5", "2 3 7", "2 7 6", "3 4 8", "3 8 7"]
    objs = _mesh_object(tmp_path, cube + "".join(f"f {f}\n" for f in faces), "scan.obj")
    with pytest.raises(ObjectSpecError) as e:
        objs.built("scan")
    assert e.value.field == "parts[0].file" and "watertight" in str(e.value)


def test_missing_spec_file_and_bad_toml_are_named(tmp_path):
    folder = tmp_path / "broken"
    folder.mkdir()
    with pytest.raises(ObjectSpecError, match="broken"):
        load_spec(folder)
    (folder / "spec.toml").write_text("name = [unclosed\n")
    with pytest.raises(ObjectSpecError, match="not valid TOML"):
        load_spec(folder)


def test_generation_refuses_a_bad_spec_and_writes_nothing(tmp_path):
    from glbench.objects.registry import generate_objects

    root = tmp_path / "objects"
    shutil.copytree(OBJECTS.objects_dir / "rubiks_cube", root / "rubiks_cube")
    (root / "rubiks_cube" / "rubiks_cube.urdf").unlink()
    text = (root / "rubiks_cube" / "spec.toml").read_text().replace("mass_kg = 0.094", "mass_kg = -1.0")
    (root / "rubiks_cube" / "spec.toml").write_text(text)
    with pytest.raises(GLBenchError, match="mass_kg"):
        generate_objects(root)
    assert not (root / "rubiks_cube" / "rubiks_cube.urdf").exists()


def test_a_grasp_in_another_resting_pose_closes_on_the_object_as_it_rests():
    """The cracker box lying (turned 90° about x, its frame's origin raised 79 mm) stands
    158 mm tall over y ∈ [−210, 0] mm: a pinch along x at 120 mm up meets its 60 mm
    thickness (the box unraised would end at 79 mm), and a line above it meets none."""
    built = OBJECTS.built("cracker_box")
    lying = GraspSpec("across", "lying", (0.0, -0.105, 0.12), 0.0, "parallel")
    a, b = closing_interval(built, lying, 0.2)
    assert (a, b) == (pytest.approx(-0.030, abs=1e-6), pytest.approx(0.030, abs=1e-6))
    above = GraspSpec("above", "lying", (0.0, -0.105, 0.17), 0.0, "parallel")
    with pytest.raises(ValueError, match="no material"):
        closing_interval(built, above, 0.2)


def test_a_tilted_grasp_closes_along_its_tilted_line(monkeypatch):
    """Tilted 30° (yaw 0), a grasp closes along (cos 30°, 0, −sin 30°) and approaches along
    (−sin 30°, 0, −cos 30°), perpendicular to it; untilted, along x and straight down. On
    the 32 mm round grip of the dumbbell the tilted line still meets 32 mm; on the bowl's
    3 mm wall, sloping 18.74°, the flush line through the centre meets 3 mm and the
    untilted one 3 / cos 18.74° = 3.17 mm."""
    flat = GraspSpec("g", "upright", (0.0, 0.0, 0.0), 0.0, "parallel")
    assert flat.closing_direction == (1.0, 0.0, -0.0) and flat.approach_direction == (-0.0, -0.0, -1.0)
    g = GraspSpec("g", "upright", (0.0, 0.0, 0.0), 0.0, "parallel", tilt_rad=math.radians(30.0))
    d, a = np.array(g.closing_direction), np.array(g.approach_direction)
    assert d == pytest.approx([math.cos(math.pi / 6), 0.0, -0.5])
    assert a == pytest.approx([-0.5, 0.0, -math.cos(math.pi / 6)])
    assert d @ a == pytest.approx(0.0, abs=1e-15)
    bar = OBJECTS.spec("dumbbell_30kg").grasps[1]
    tilted_bar = dataclasses.replace(bar, tilt_rad=math.radians(30.0))
    a0, b0 = closing_interval(OBJECTS.built("dumbbell_30kg"), tilted_bar, 0.1)
    assert 0.032 * math.cos(math.pi / 32) - 1e-9 < b0 - a0 < 0.032 + 1e-9  # a 32-gon: flats to corners
    bowl = OBJECTS.spec("bowl").grasps[0]
    assert math.degrees(bowl.tilt_rad) == pytest.approx(18.74)
    monkeypatch.setattr("glbench.objects.grasp.PAD_LINES_M", (0.0,))  # the centre line alone
    a1, b1 = closing_interval(OBJECTS.built("bowl"), bowl, 0.05)
    assert b1 - a1 == pytest.approx(0.003, abs=2e-5)
    a2, b2 = closing_interval(OBJECTS.built("bowl"), dataclasses.replace(bowl, tilt_rad=0.0), 0.05)
    assert b2 - a2 == pytest.approx(0.003 / math.cos(bowl.tilt_rad), abs=2e-5)


def test_a_fragile_shell_gets_its_stiffness_as_contact_stiffness():
    spec = OBJECTS.spec("egg")
    assert spec.compression is not None and spec.compression.stiffness_n_per_m == pytest.approx(1.3e5)
    world = World(settings_for("transmission"))
    try:
        obj = load_object(world, OBJECTS, "egg")
        info = pb.getDynamicsInfo(obj.body, -1, physicsClientId=world.client)
        damping, stiffness = info[8], info[9]
        # two contacts in series make the plates' 130 N/mm; each critically damped
        assert stiffness == pytest.approx(2.6e5)
        assert damping == pytest.approx(2.0 * math.sqrt(2.6e5 * 0.058))
        rigid = load_object(world, OBJECTS, "coin", (0.2, 0.0))
        assert pb.getDynamicsInfo(rigid.body, -1, physicsClientId=world.client)[9] < 0.0  # solver default
    finally:
        world.close()


def test_a_tracked_material_point_moves_with_the_object_and_the_table_contact_is_seen():
    world = World(settings_for("transmission"))
    try:
        obj = load_object(world, OBJECTS, "rubiks_cube")
        for _ in range(400):
            world.step()
        assert obj.on_table()
        corner = obj.tracker((0.0285, 0.0285, 0.057))  # the top corner at +x, +y
        turned = pb.getQuaternionFromEuler([0.0, 0.0, math.pi / 2])
        pb.resetBasePositionAndOrientation(obj.body, [0.0, 0.0, 0.3], turned, physicsClientId=world.client)
        world.step()  # contacts are found in a step
        # turned 90° about z and raised: the corner went to (−y, +x) of the centre, and up
        x, y, z = corner()
        com = obj.com_m()
        assert (x - com[0], y - com[1]) == (pytest.approx(-0.0285, abs=1e-4), pytest.approx(0.0285, abs=1e-4))
        assert z > 0.3 and not obj.on_table()
    finally:
        world.close()


def _collision_extent_m(world: World, body: int, centre: np.ndarray, axis: int, half_m: float) -> float:
    """The collision shape's extent [m] along ``axis`` through ``centre``, read with a
    2 mm probe cube (a box primitive: exact in Bullet) 5 mm off each side."""
    c = world.client
    shape = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=[0.001] * 3, physicsClientId=c)
    probe = pb.createMultiBody(0.0, shape, basePosition=[1.0, 1.0, 1.0], physicsClientId=c)
    reach = []
    for sign in (1.0, -1.0):
        offset = np.zeros(3)
        offset[axis] = sign * (half_m + 0.006)
        pb.resetBasePositionAndOrientation(probe, (centre + offset).tolist(), [0, 0, 0, 1], physicsClientId=c)
        gap = min(p[8] for p in pb.getClosestPoints(body, probe, 0.05, physicsClientId=c))
        reach.append(half_m + 0.005 - gap)
    pb.removeBody(probe, physicsClientId=c)
    return float(sum(reach))


@pytest.mark.parametrize(
    "name", ["cube_125", "cylinder_switch_40deg", "tennis_ball", "rubiks_cube", "foam_brick", "coin", "paper_sheet"]
)
def test_collision_shapes_are_the_spec_size_within_0_2_mm(name):
    # PyBullet sweeps a URDF mesh hull by a 1 mm margin: unshrunk, the cube collided as
    # 127 mm; the coin, too thin to be shrunk by it, as 3.85 mm thick
    spec = OBJECTS.spec(name)
    world = World(settings_for("transmission"), table=False)
    try:
        obj = load_object(world, OBJECTS, name, (0.0, 0.0), height_m=0.0, fixed=True)
        centre = np.array([0.0, 0.0, 0.5 * spec.size_m[2]])
        for axis in range(3):
            extent = _collision_extent_m(world, obj.body, centre, axis, 0.5 * spec.size_m[axis])
            assert extent == pytest.approx(spec.size_m[axis], abs=2e-4), f"axis {axis}: {extent * 1e3:.3f} mm"
    finally:
        world.close()


def test_a_thick_hull_is_shrunk_by_the_margin_and_a_thin_one_refused():
    box = trimesh.creation.box((0.010, 0.020, 0.030))
    shrunk = shrunk_hull(box)
    assert shrunk is not None
    np.testing.assert_allclose(shrunk.extents, np.array([0.010, 0.020, 0.030]) - 2 * HULL_MARGIN_M, atol=1e-9)
    thin = trimesh.creation.box((0.020, 0.020, 0.0020))
    assert shrunk_hull(thin) is None  # 2 mm: too thin for 1 mm a side and a core
    assert margin_room_m(thin) == pytest.approx(0.5 * (0.0020 - MIN_CORE_M))
    assert shrunk_hull(thin, 0.0005).extents == pytest.approx([0.019, 0.019, 0.0010])


def test_a_piece_too_thin_for_its_margin_is_refused_naming_the_field():
    spec = OBJECTS.spec("coin")
    with pytest.raises(ObjectSpecError, match=r"collision_margin_m.*at most 0\.00091 m"):
        render_object(build(dataclasses.replace(spec, collision_margin_m=URDF_COLLISION_MARGIN_M), OBJECTS.objects_dir))

"""Ground truth (:mod:`glbench.sim.truth`): the per-phalanx contact sums in plain floats
are the numpy reference's, to the bit."""

from __future__ import annotations

import math

import numpy as np
import pybullet as pb

from glbench.description.gl_robot import FINGERS
from glbench.driver import DriverCommand
from glbench.mechanism.params import PHALANX_NAMES
from glbench.sim.agreement import current_for_force, pinch_rig
from glbench.sim.truth import NO_CONTACT, PhalanxContact, contact_on


def _contact_reference(client: int, body: int, link: int, obj: int) -> PhalanxContact:
    """:func:`contact_on` as it was written in numpy: the reference it must equal."""
    points = pb.getContactPoints(bodyA=body, bodyB=obj, linkIndexA=link, physicsClientId=client)
    normal = 0.0
    force = np.zeros(3)
    friction = np.zeros(3)
    weighted = np.zeros(3)
    for cp in points:
        fn = float(cp[9])
        n_on_b = np.array(cp[7])
        f1 = float(cp[10]) * np.array(cp[11])
        f2 = float(cp[12]) * np.array(cp[13])
        normal += fn
        force += -fn * n_on_b + f1 + f2
        friction += f1 + f2
        weighted += fn * np.array(cp[6])
    point = tuple(weighted / normal) if normal > 0.0 else (float("nan"),) * 3
    return PhalanxContact(normal, float(np.linalg.norm(friction)), tuple(force), point)  # type: ignore[arg-type]


def _same(a: float, b: float) -> bool:
    return (math.isnan(a) and math.isnan(b)) or a == b


def test_the_contact_sums_are_the_numpy_references_to_the_bit():
    rig = pinch_rig(50.0, fidelity="transmission")
    try:
        command = DriverCommand(speed_rpm=60.0, current_limit_a=current_for_force(50.0, 100.0))
        touching = 0
        for tick in range(3000):
            rig.tick(command)
            if tick % 50:
                continue
            for f in FINGERS:
                for p in PHALANX_NAMES:
                    link = rig.robot.link[f"{f}_{p}"]
                    fast = contact_on(rig.world.client, rig.robot.body, link, rig.obj)
                    ref = _contact_reference(rig.world.client, rig.robot.body, link, rig.obj)
                    touching += fast.touching
                    assert fast.normal_n == ref.normal_n and fast.friction_n == ref.friction_n
                    assert fast.force_on_object_n == ref.force_on_object_n
                    assert all(_same(a, b) for a, b in zip(fast.point_m, ref.point_m, strict=True))
                    if fast is NO_CONTACT:  # no contact point at all
                        assert ref == NO_CONTACT or not ref.touching
        assert touching > 20  # the pads pressed the posts for most of the samples
    finally:
        rig.world.close()


def test_one_contact_query_gives_each_links_and_each_fingers_sums():
    """The grouped query of a full sample and the grip's per-finger and per-phalanx
    normals are the per-link query's sums, to the bit."""
    from glbench.sim.truth import contacts_on, finger_normals_n

    rig = pinch_rig(50.0, fidelity="transmission", friction=0.5)
    try:
        command = DriverCommand(speed_rpm=60.0, current_limit_a=current_for_force(50.0, 100.0))
        c, body = rig.world.client, rig.robot.body
        links = [rig.robot.link[f"{f}_{p}"] for f in FINGERS for p in PHALANX_NAMES]
        touching = 0
        for tick in range(3000):
            rig.tick(command)
            if tick % 50:
                continue
            grouped = contacts_on(c, body, links, rig.obj)
            assert grouped == [contact_on(c, body, link, rig.obj) for link in links]
            truth = rig.truth()
            assert rig.finger_normals_n() == [truth.total_normal_n(f) for f in FINGERS]
            assert rig.phalanx_normals_n() == [[truth.contacts[f][p].normal_n for p in PHALANX_NAMES] for f in FINGERS]
            assert rig.switch_contact_n() == truth.switch_contact_n()
            # the world's contact list holds each pair one way round: read from either side
            seen_from_obj = pb.getContactPoints(bodyA=rig.obj, bodyB=body, physicsClientId=c)
            obj_links = sorted({cp[3] for cp in seen_from_obj})
            per_link = [sum(float(cp[9]) for cp in seen_from_obj if cp[3] == link) for link in obj_links]
            assert finger_normals_n(rig.world, rig.obj, [obj_links], body) == [sum(per_link)]
            touching += truth.total_normal_n() > 0.0
        assert touching > 20
    finally:
        rig.world.close()

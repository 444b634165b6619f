"""Pipe-body contact between tool joints in a sharp dogleg (exudrill.body_contact).

Drill pipe (5" body, 6.5" tool joints every 9 m) pulled up through a 15 deg/30 m build in an
8.5" hole: under tension the pipe runs nearly straight between its tool joints, so its body
touches the inner wall between them.  The reference is a fine stiff-string mesh (4 elements
per joint, the tool-joint radius at the joint nodes and the body radius at the others, no
mid-span contacts); the coarse mesh has one element per joint (the joints at the nodes) with
and without the mid-span body contact of eq. (1) of :mod:`exudrill.body_contact`.

Documented direction: without body contact the coarse mesh puts the whole dogleg wall force
on the tool joints (248.5 kN, 37 % more than the fine mesh's joints); with it the split
between joints and body follows the fine mesh (measured: body 80.6 kN against 71.8 kN, joints
177.1 kN against 180.9 kN).  The hook loads of all three agree within 0.1 % (the sum of the
wall forces hardly changes, only where they act).
"""

import dataclasses

import numpy as np
import pytest

from exudrill.stiff_string import stiff_string
from exudrill.string.synthetic import UniformSection, planar_geometry
from exudrill.wellpath import Trajectory

JOINT = 9.0  # m
BODY_OD, TOOL_JOINT_OD, HOLE = 0.127, 0.1651, 0.2159  # m
BUILD_START, BUILD_LENGTH = 90.0, 80.0  # m: 40 deg at 15 deg/30 m
MUD = 1200.0


def _geometry(element_length):
    md = [0.0, BUILD_START, BUILD_START + BUILD_LENGTH, BUILD_START + BUILD_LENGTH + 360.0]
    pipe_length = JOINT * round((BUILD_START + BUILD_LENGTH + 180.0) / JOINT)
    sections = [UniformSection(pipe_length, BODY_OD, 0.1086, linear_mass=29.0,
                               contact_diameter=TOOL_JOINT_OD),
                UniformSection(md[-1] - pipe_length, 0.2032, 0.0714, name="collar")]
    g = planar_geometry(sections, element_length, hole_diameter=HOLE, friction=0.25)
    path = Trajectory(np.asarray(md), np.radians([0.0, 0.0, 40.0, 40.0]), np.zeros(4))
    nodes = g.node_md
    inclination = path.inclination(nodes)
    dogleg = np.array([path.interval_dogleg_between(a, b)
                       for a, b in zip(nodes[:-1], nodes[1:], strict=True)])
    return dataclasses.replace(
        g, node_position=path.position(nodes), node_tangent=path.tangent(nodes),
        node_curvature=path.curvature_vector(nodes), node_inclination=inclination,
        node_azimuth=path.azimuth(nodes), element_dogleg=dogleg,
        element_inclination=0.5 * (inclination[:-1] + inclination[1:])), pipe_length


def _in_dogleg(md):
    return (md > BUILD_START) & (md < BUILD_START + BUILD_LENGTH + 10.0)


@pytest.fixture(scope="module")
def results():
    coarse, pipe_length = _geometry(JOINT)
    fine, _ = _geometry(JOINT / 4.0)
    # fine mesh: tool joints at the joint nodes, pipe body between, collars below
    phase = np.mod(fine.node_md + 1e-6, JOINT)
    radius = np.where(phase < 1e-3, 0.5 * TOOL_JOINT_OD, 0.5 * BODY_OD)
    radius[fine.node_md >= pipe_length - 1e-6] = 0.5 * 0.2032
    out = {
        "coarse": stiff_string(coarse, "pick_up", mud_density_outside=MUD),
        "coarse+body": stiff_string(coarse, "pick_up", mud_density_outside=MUD,
                                    body_contact=True),
        "fine": stiff_string(fine, "pick_up", mud_density_outside=MUD, contact_radius=radius),
    }
    return out, coarse, radius


def test_hook_loads_agree_with_and_without_body_contact(results):
    out, _, _ = results
    reference = out["fine"].hook_load
    for name in ("coarse", "coarse+body"):
        assert out[name].hook_load == pytest.approx(reference, rel=0.002)


def test_body_contact_carries_the_fine_mesh_share_of_the_dogleg_wall_force(results):
    out, _, radius = results
    fine = out["fine"]
    dogleg = _in_dogleg(fine.node_md)
    body_nodes = np.isclose(radius, 0.5 * BODY_OD)
    fine_body = fine.side_force[dogleg & body_nodes].sum()
    fine_joints = fine.side_force[dogleg & ~body_nodes].sum()
    assert fine_body > 0.2 * fine_joints  # the body really touches in the reference
    with_body = out["coarse+body"]
    body = with_body.body_side_force[_in_dogleg(with_body.element_md)].sum()
    joints = with_body.side_force[_in_dogleg(with_body.node_md)].sum()
    assert body == pytest.approx(fine_body, rel=0.2)
    assert joints == pytest.approx(fine_joints, rel=0.1)
    # the penalty holds the mid-span body at the wall (millimetres)
    assert np.max(with_body.profiles.body_penetration) < 0.01


def test_without_body_contact_the_joints_take_it_all(results):
    out, _, radius = results
    fine = out["fine"]
    dogleg = _in_dogleg(fine.node_md)
    fine_joints = fine.side_force[dogleg & np.isclose(radius, 0.5 * TOOL_JOINT_OD)].sum()
    plain = out["coarse"]
    assert np.all(plain.body_side_force == 0.0)
    assert plain.side_force[_in_dogleg(plain.node_md)].sum() > 1.2 * fine_joints

"""Pipe-body contact at the element mid-points: shape, load transfer, Jacobian, statics."""

import numpy as np
import pytest

from exudrill.body_contact import PipeBodyContact, scatter_pairs, tension_shape_factor
from exudrill.contact import WallContact, rotation_matrices, rotation_vectors
from exudrill.errors import ConfigError
from exudrill.stiff_string import friction_loads, stiff_string_model
from exudrill.string.beam import BeamDamping, BeamStringModel, build
from exudrill.string.synthetic import UniformSection, planar_geometry

#: No structural damping: its strain-rate loads couple every element's nodes too, which
#: would hide whether the body contact's coupling is there (fluid drag is node-local).
NO_SECTION_DAMPING = BeamDamping(axial_ratio=0.0, torsional_ratio=0.0, bending_ratio=0.0,
                                 fluid_lateral=20.0)
#: 5" pipe with 6 5/8" tool joints in 8 1/2" hole: node clearance 23.8 mm, body 44.45 mm.
JOINT_OD = 0.1683


def _inclined_geometry(length=60.0):
    return planar_geometry([UniformSection(length, 0.127, 0.1086, contact_diameter=JOINT_OD)],
                           10.0, start_inclination=1.0, friction=0.3)


def _low_side(geometry):
    t = geometry.node_tangent
    low = np.array([0.0, 0.0, 1.0]) - t[:, 2:3] * t
    low /= np.linalg.norm(low, axis=1)[:, None]
    return low, np.cross(t, low)


def _bowed_state(model, node_offset, tilt=0.01, stretch=1e-3, seed=7):
    """Coordinates with the nodes ``node_offset`` towards the low side and the node axes
    tilted by ``+-tilt`` in turn, so every other element bows into the low side; the elements
    are stretched by ``stretch`` [m] each so that ``phi < 1`` (the lever depends on ``q``)."""
    g = model.geometry
    nn = g.node_count
    low, side = _low_side(g)
    rng = np.random.default_rng(seed)
    q = model.initial_coordinates().reshape(nn, 6)
    q[:, :3] -= model.initial_offset  # from the axis, not from a model's start offset
    q[:, :3] += (node_offset * low + stretch * np.arange(nn)[:, None] * g.node_tangent
                 + rng.normal(0.0, 1e-4, (nn, 3)))
    _, rot = model.configuration(q)
    turn = rotation_matrices((tilt * (-1.0) ** np.arange(nn))[:, None] * side)
    q[:, 3:] = (rotation_vectors(np.einsum("nij,njk->nik", turn, rot))
                - model.reference_rotation)
    return q


def _body_model(**kwargs):
    g = _inclined_geometry()
    model = BeamStringModel(g, body_contact=True, damping=NO_SECTION_DAMPING, **kwargs)
    # nodes 1 mm off the wall; the bowed elements' bodies 0.6-1 mm into it
    q = _bowed_state(model, model.contact.clearance(g.node_md)[0] - 1e-3)
    rng = np.random.default_rng(11)
    qt = rng.normal(0.0, 0.05, q.shape)
    qt[:, 3] += 3.0  # rotating: friction slip well above the regularisation velocity
    model.state.speed_setpoint = 3.0
    return model, q, qt


def _touching(model, q):
    pen = model.body_contact_state(q).state.penetration
    touching = np.flatnonzero(pen > 0.0)
    # otherwise the coupling checks below are vacuous; off the transition (0.1 mm) kink
    assert touching.size >= 2 and np.all(pen[touching] > 2e-4)
    assert np.all(model.contact_state(q).penetration < -5e-4)  # nodes free: body loads only
    return touching, np.flatnonzero(pen < -1e-3)


# ------------------------------------------------------------------------------ eq. (1)
def test_tension_shape_factor_limits_and_series():
    ei, length = 2.0e6, 10.0

    def tension(u):  # inverse of u = L sqrt(T / EI)
        return ei * (np.asarray(u) / length) ** 2

    assert np.array_equal(tension_shape_factor([0.0, -1e3, -1e9], length, ei), np.ones(3))
    # (4/u) tanh(u/4) = 1 - u^2/48 + u^4/1920 - ...: the two-term series is off by u^4/1920
    for u in (1e-4, 0.999e-3, 1.001e-3, 1e-2, 0.1, 0.3):
        phi = tension_shape_factor(tension(u), length, ei)
        assert abs(phi - (1.0 - u * u / 48.0)) <= 1.01 * u**4 / 1920.0 + 1e-15
    # taut limit: the bow shrinks like 4/u (a chord with short bends at the ends)
    assert tension_shape_factor(tension(200.0), length, ei) == pytest.approx(4.0 / 200.0,
                                                                             rel=1e-6)
    assert np.isfinite(tension_shape_factor(tension(1e8), length, ei))


@pytest.mark.parametrize("kl", [0.0, 0.5, 2.0, 8.0, 30.0])
def test_bow_equals_the_beam_column_with_end_slopes(kl):
    """Eq. (1) against ``EI w'''' - T w'' = 0``, ``w(0) = w(L) = 0``, ``w'(0) = -w'(L) =
    theta`` solved as a linear system: mid deflection ``theta tanh(kL/4) / k``."""
    length, theta, ei = 9.0, 0.01, 3.0e6
    k = kl / length
    tension = ei * k * k
    h = 0.125 * length * tension_shape_factor(tension, length, ei)
    # eq. (1) lateral offset: a_i - a_j = (0, 2 theta) for small slopes
    offset = 2.0 * theta * h
    if kl == 0.0:
        exact = 0.25 * theta * length  # Hermite cubic (here the parabola theta x (1 - x/L))
    else:
        # w = c0 + c1 s + c2 cosh(k s) + c3 sinh(k s), s = x - L/2 (well conditioned)
        a = 0.5 * length

        def basis(s):
            return np.array([1.0, s, np.cosh(k * s), np.sinh(k * s)])

        def slope(s):
            return np.array([0.0, 1.0, k * np.sinh(k * s), k * np.cosh(k * s)])

        c = np.linalg.solve(np.array([basis(-a), basis(a), slope(-a), slope(a)]),
                            [0.0, 0.0, theta, -theta])
        exact = basis(0.0) @ c
        assert exact == pytest.approx(theta * np.tanh(0.25 * kl) / k, rel=1e-10)
    assert offset == pytest.approx(exact, rel=1e-10)


def test_untensioned_midpoint_lies_on_a_circular_arc():
    radius, length = 500.0, 10.0
    g = planar_geometry([UniformSection(50.0)], length, start_inclination=0.5,
                        build_rate=1.0 / radius)
    x, t = g.node_position, g.node_tangent
    centre = x[0] + g.node_curvature[0] * radius**2  # curvature vector = normal / R
    assert np.allclose(np.linalg.norm(x - centre, axis=1), radius, rtol=0.0, atol=1e-9)
    pc = PipeBodyContact(g, WallContact(g), tension_shape=False)
    xm, h = pc.midpoints(x[:-1], x[1:], t[:-1], t[1:])
    assert np.allclose(h, length / 8.0, rtol=1e-15)
    # Hermite error ~ L^4 / (384 R^3) = 2e-7 m; the chord midpoint is the sagitta 25 mm off
    tolerance = length**4 / (8.0 * radius**3)
    assert np.max(np.abs(np.linalg.norm(xm - centre, axis=1) - radius)) < tolerance
    chord_mid = 0.5 * (x[:-1] + x[1:])
    arc_mid = centre + radius * (chord_mid - centre) / np.linalg.norm(
        chord_mid - centre, axis=1)[:, None]
    assert np.max(np.linalg.norm(xm - arc_mid, axis=1)) < tolerance
    assert np.min(np.linalg.norm(chord_mid - arc_mid, axis=1)) > 1000.0 * tolerance
    # the arc's chord is shorter than the beam: compression keeps the Hermite shape
    shaped = PipeBodyContact(g, WallContact(g), tension_shape=True)
    assert np.array_equal(shaped.midpoints(x[:-1], x[1:], t[:-1], t[1:])[0], xm)


# ------------------------------------------------------------------------------ eq. (2)
def _random_pairs(rng, count=9):
    def unit(v):
        return v / np.linalg.norm(v, axis=1)[:, None]
    xi = rng.normal(0.0, 1e3, (count, 3))
    xj = xi + 9.0 * unit(rng.normal(size=(count, 3)))
    return (xi, xj, unit(rng.normal(size=(count, 3))), unit(rng.normal(size=(count, 3))),
            rng.uniform(0.5, 1.5, count))


def test_node_loads_have_the_midpoint_resultant():
    rng = np.random.default_rng(1)
    xi, xj, ai, aj, h = _random_pairs(rng)
    force = rng.normal(0.0, 1e3, xi.shape)
    moment = rng.normal(0.0, 1e2, xi.shape)
    load_i, load_j = PipeBodyContact.node_loads(force, moment, ai, aj, h)
    xm = 0.5 * (xi + xj) + h[:, None] * (ai - aj)  # eq. (1) with these levers
    assert np.allclose(load_i[:, :3] + load_j[:, :3], force, rtol=0.0, atol=1e-10 * 1e3)
    about_origin = (np.cross(xi, load_i[:, :3]) + load_i[:, 3:] + np.cross(xj, load_j[:, :3])
                    + load_j[:, 3:])
    expected = np.cross(xm, force) + moment
    assert np.max(np.abs(about_origin - expected)) < 1e-10 * np.max(np.abs(expected))
    # scatter: element e loads nodes e and e+1
    total = scatter_pairs(load_i, load_j)
    assert total.shape == (10, 6)
    assert np.allclose(total[0], load_i[0]) and np.allclose(total[-1], load_j[-1])
    assert np.allclose(total[4], load_j[3] + load_i[4])


def test_node_loads_do_the_virtual_power_of_the_midpoint_motion():
    """``v_m``, ``w_m`` of the module docstring are the rates of eq. (1) with ``h`` held,
    eq. (2) does their power, and :meth:`evaluate_pairs` feeds them to the contact law."""
    g = _inclined_geometry()
    pc = PipeBodyContact(g, WallContact(g), tension_shape=False)  # h = L/8: held exactly
    rng = np.random.default_rng(2)
    ne = g.element_count
    low, _ = _low_side(g)
    # bodies 4-11 mm into the wall (clearance 44.45 mm), tilted axes bow them by < 4 mm
    x = g.node_position + 0.052 * low + rng.normal(0.0, 1e-3, (ne + 1, 3))
    axes = g.node_tangent + rng.normal(0.0, 0.002, (ne + 1, 3))
    axes /= np.linalg.norm(axes, axis=1)[:, None]
    v = rng.normal(0.0, 0.1, x.shape)
    w = rng.normal(0.0, 0.2, x.shape)
    xi, xj, ai, aj = x[:-1], x[1:], axes[:-1], axes[1:]
    vi, vj, wi, wj = v[:-1], v[1:], w[:-1], w[1:]
    h = pc.lever(xi, xj)
    vm = 0.5 * (vi + vj) + h[:, None] * (np.cross(wi, ai) - np.cross(wj, aj))
    wm = 0.5 * (wi + wj)

    def midpoint_at(time):
        turn = rotation_matrices(w * time)
        a = np.einsum("nij,nj->ni", turn, axes)
        return pc.midpoints(xi + vi * time, xj + vj * time, a[:-1], a[1:])[0]

    step = 1e-6
    rate = (midpoint_at(step) - midpoint_at(-step)) / (2.0 * step)
    assert np.max(np.abs(rate - vm)) < 1e-8 * np.max(np.abs(vm))
    force = rng.normal(0.0, 1e3, xi.shape)
    moment = rng.normal(0.0, 1e2, xi.shape)
    load_i, load_j = pc.node_loads(force, moment, ai, aj, h)
    power_mid = np.einsum("ij,ij->i", force, vm) + np.einsum("ij,ij->i", moment, wm)
    power_nodes = (np.einsum("ij,ij->i", load_i[:, :3], vi)
                   + np.einsum("ij,ij->i", load_i[:, 3:], wi)
                   + np.einsum("ij,ij->i", load_j[:, :3], vj)
                   + np.einsum("ij,ij->i", load_j[:, 3:], wj))
    assert np.allclose(power_nodes, power_mid, rtol=1e-10, atol=1e-10 * np.max(np.abs(power_mid)))
    # the contact law sees exactly this motion of the mid-points (damping, friction slip)
    result = pc.evaluate_pairs(xi, xj, ai, aj, vi, vj, wi, wj)
    direct = pc.points.evaluate(result.position, vm, wm)
    assert np.all(direct.normal_force > 0.0)
    assert np.allclose(result.state.force, direct.force, rtol=1e-12, atol=1e-9)
    assert np.allclose(result.state.moment, direct.moment, rtol=1e-12, atol=1e-9)
    at_rest = pc.evaluate_pairs(xi, xj, ai, aj, 0 * vi, 0 * vj, 0 * wi, 0 * wj)
    assert not np.allclose(at_rest.state.force, result.state.force, rtol=1e-3)
    expected_i, expected_j = pc.node_loads(direct.force, direct.moment, ai, aj, h)
    assert np.allclose(result.load_i, expected_i) and np.allclose(result.load_j, expected_j)


# ------------------------------------------------------------------------------ beam string
@pytest.fixture(scope="module")
def body_model():
    return _body_model()


def _central_jacobian(model, t, q, qt, f_q, f_qt):
    """``-(f_q d/dq + f_qt d/dqt)`` of the full :meth:`node_forces`, all columns."""
    size = q.size
    out = np.empty((size, size))
    step = 1e-7 / max(f_q, f_qt)
    for column in range(size):
        node, k = divmod(column, 6)
        plus, minus = (q.copy(), qt.copy()), (q.copy(), qt.copy())
        plus[0][node, k] += step * f_q
        plus[1][node, k] += step * f_qt
        minus[0][node, k] -= step * f_q
        minus[1][node, k] -= step * f_qt
        out[:, column] = -(model.node_forces(t, *plus)
                           - model.node_forces(t, *minus)).reshape(-1) / (2.0 * step)
    return out


@pytest.mark.parametrize("f_q, f_qt", [(1.0, 0.0), (0.0, 1.0), (3.9e-5, 7.5e-3)])
def test_jacobian_with_body_contact_matches_central_differences(body_model, f_q, f_qt):
    model, q, qt = body_model
    assert model.static_slip is None  # friction from the node velocities
    touching, free = _touching(model, q)
    dense = model.jacobian_matrix(0.3, q, qt, f_q, f_qt).toarray()
    reference = _central_jacobian(model, 0.3, q, qt, f_q, f_qt)
    scale = np.max(np.abs(reference))
    tolerance = 1e-4 * scale  # forward differences inside: measured ~2e-6
    assert np.max(np.abs(dense - reference)) < tolerance
    for e in range(model.geometry.element_count):
        upper = reference[6 * e:6 * e + 6, 6 * e + 6:6 * e + 12]
        lower = reference[6 * e + 6:6 * e + 12, 6 * e:6 * e + 6]
        if e in touching:  # the coupling is real: dropping it would fail by far
            assert min(np.max(np.abs(upper)), np.max(np.abs(lower))) > 100.0 * tolerance
        if e in free:
            assert np.count_nonzero(dense[6 * e:6 * e + 6, 6 * e + 6:6 * e + 12]) == 0
            assert np.count_nonzero(dense[6 * e + 6:6 * e + 12, 6 * e:6 * e + 6]) == 0


def test_jacobian_reuses_the_residual_forces_with_body_contact(body_model):
    model, q, qt = body_model
    _touching(model, q)
    plain = model.jacobian_matrix(0.3, q, qt, 3.9e-5, 7.5e-3).toarray()
    reused = model.jacobian_matrix(0.3, q, qt, 3.9e-5, 7.5e-3,
                                   base_forces=model.generalized_force(0.3, q, qt)).toarray()
    # only the round-off of adding and removing the coupled loads, over the step
    assert np.allclose(reused, plain, rtol=0.0, atol=1e-9 * np.max(np.abs(plain)))


def test_exudyn_callbacks_with_body_contact(body_model):
    model, q6, qt6 = body_model
    _touching(model, q6)
    _, system = build(model)
    force, jacobian = system._user_functions
    q, qt = q6.reshape(-1), qt6.reshape(-1)
    other = (q + 1e-5, qt)  # the second state misses the forces' cache
    for state in ((q, qt), other):
        f = np.asarray(force(system.mbs, 0.3, 0, list(q), list(qt)))
        assert np.array_equal(f, model.generalized_force(0.3, q, qt))
        dense = jacobian(system.mbs, 0.3, 0, list(state[0]), list(state[1]), 3.9e-5,
                         7.5e-3).Convert2DenseMatrix()
        expected = model.jacobian_matrix(0.3, state[0], state[1], 3.9e-5, 7.5e-3).toarray()
        assert np.allclose(dense, expected, rtol=0.0, atol=1e-9 * np.max(np.abs(expected)))
        assert np.count_nonzero(dense[:6, 6:12]) > 0  # element 0 touches: coupled block
        assert np.array_equal(model.node_forces(0.3, q6, qt6).reshape(-1), f)


def test_body_loads_add_to_the_node_loads_and_switch_off(body_model):
    model, q, qt = body_model
    g = model.geometry
    plain = BeamStringModel(g, body_contact=False, damping=NO_SECTION_DAMPING)
    default = BeamStringModel(g, damping=NO_SECTION_DAMPING)
    for m in (plain, default):
        m.state.speed_setpoint = 3.0
        assert m.body_contact is None and m.body_contact_state(q, qt) is None
    base = plain.node_forces(0.3, q, qt)
    assert np.array_equal(default.node_forces(0.3, q, qt), base)
    # with the body on: exactly the scattered eq. (2) loads, moments in the node frames
    body = model.body_contact_state(q, qt)
    _, rot = model.configuration(q)
    load_i, load_j = body.load_i.copy(), body.load_j.copy()
    load_i[:, 3:] = np.einsum("nji,nj->ni", rot[:-1], load_i[:, 3:])
    load_j[:, 3:] = np.einsum("nji,nj->ni", rot[1:], load_j[:, 3:])
    extra = model.node_forces(0.3, q, qt) - base
    assert np.max(np.abs(extra)) > 1e3
    assert np.allclose(extra, scatter_pairs(load_i, load_j), rtol=0.0,
                       atol=1e-12 * np.max(np.abs(base)))
    # string on the axis: no mid-point touches, nothing added
    q0 = model.initial_coordinates().reshape(-1, 6)
    assert np.all(model.body_contact_state(q0).state.normal_force == 0.0)
    assert np.array_equal(model.node_forces(0.3, q0, qt), plain.node_forces(0.3, q0, qt))


def test_body_contact_options():
    g = _inclined_geometry(20.0)
    with pytest.raises(ConfigError):
        BeamStringModel(g, body_contact="yes")
    # True without wall contact quietly means none; an explicit PipeBodyContact is an error
    assert BeamStringModel(g, wall_contact=False, body_contact=True).body_contact is None
    assert BeamStringModel(g, wall_contact=False,
                           body_contact=True).body_contact_state(np.zeros(18)) is None
    own = PipeBodyContact(g, WallContact(g))
    with pytest.raises(ConfigError):
        BeamStringModel(g, wall_contact=False, body_contact=own)
    model = BeamStringModel(g, body_contact=True)
    assert np.allclose(model.body_contact.body_radius, 0.0635)
    assert np.allclose(model.contact.contact_radius, 0.5 * JOINT_OD)


# ------------------------------------------------------------------------------ statics
def test_static_friction_loads_include_the_body_contacts():
    mu = 0.3
    g = _inclined_geometry()
    model = stiff_string_model(g, body_contact=True, friction=mu)
    model.static_slip = (-100.0, 0.0)  # pick-up, 1e4 v_reg: full Coulomb friction
    # nodes 0.2 mm into the wall and every other element bowing 4-5 mm into it
    q = _bowed_state(model, model.contact.clearance(g.node_md)[0] + 2e-4)
    nodes = model.contact_state(q).normal_force
    body = model.body_contact_state(q)
    assert np.all(nodes > 0.0) and np.count_nonzero(body.state.normal_force) >= 2
    assert np.sum(body.state.normal_force) > np.sum(nodes)  # the body term is not a detail
    loads = friction_loads(model, q)
    t = g.node_tangent[0]  # straight hole: one axis; pick-up friction pulls downhole
    total = mu * (np.sum(nodes) + np.sum(body.state.normal_force)) * t
    assert np.allclose(loads[:, :3].sum(axis=0), total, rtol=0.0,
                       atol=1e-6 * np.linalg.norm(total))
    # about the origin the body friction acts at the mid-points of eq. (1)
    x, _ = model.configuration(q)
    friction_at_nodes = mu * nodes[:, None] * t
    friction_at_mid = mu * body.state.normal_force[:, None] * t
    expected = (np.cross(x, friction_at_nodes).sum(axis=0)
                + np.cross(body.position, friction_at_mid).sum(axis=0))
    moment = (np.cross(x, loads[:, :3]) + loads[:, 3:]).sum(axis=0)
    assert np.allclose(moment, expected, rtol=0.0, atol=1e-6 * np.max(np.abs(expected)))


def test_section_damping_jacobian_and_callbacks_with_body_contact():
    """With section damping (and pipe-body contact) the velocity part of the Jacobian matches
    central differences of the node forces (the damping loads are linear in the velocities,
    their velocity blocks are exact), and the Exudyn callback's fixed-pattern triplets give
    the model's Jacobian."""
    g = _inclined_geometry()
    model = BeamStringModel(g, body_contact=True, section_damping=True,
                            damping=BeamDamping(axial_ratio=0.05, torsional_ratio=0.05,
                                                bending_ratio=0.05))
    assert model.section_damping is not None
    q = _bowed_state(model, model.contact.clearance(g.node_md)[0] - 1e-3)
    rng = np.random.default_rng(12)
    qt = rng.normal(0.0, 0.05, q.shape)
    qt[:, 3] += 3.0
    model.state.speed_setpoint = 3.0
    _touching(model, q)
    dense = model.jacobian_matrix(0.3, q, qt, 0.0, 1.0).toarray()
    reference = _central_jacobian(model, 0.3, q, qt, 0.0, 1.0)
    undamped = BeamStringModel(g, body_contact=True, damping=NO_SECTION_DAMPING)
    undamped.state.speed_setpoint = 3.0
    damping_part = reference - _central_jacobian(undamped, 0.3, q, qt, 0.0, 1.0)
    assert np.max(np.abs(damping_part)) > 0.1 * np.max(np.abs(reference))  # not vacuous
    assert np.max(np.abs(dense - reference)) < 1e-4 * np.max(np.abs(reference))
    _, system = build(model)
    force, jacobian = system._user_functions
    flat_q, flat_qt = q.reshape(-1), qt.reshape(-1)
    f = np.asarray(force(system.mbs, 0.3, 0, list(flat_q), list(flat_qt)))
    assert np.array_equal(f, model.generalized_force(0.3, flat_q, flat_qt))
    for factors in ((3.9e-5, 7.5e-3), (0.0, 1.0)):
        via_exudyn = jacobian(system.mbs, 0.3, 0, list(flat_q), list(flat_qt),
                              *factors).Convert2DenseMatrix()
        expected = model.jacobian_matrix(0.3, flat_q, flat_qt, *factors).toarray()
        assert np.allclose(via_exudyn, expected, rtol=0.0,
                           atol=1e-9 * np.max(np.abs(expected)))

"""The beam-string model: sections, reference, loads and their Jacobian (fast, small models)."""

import exudyn as exu
import numpy as np
import pytest

from exudrill.contact import WallContact, rotation_vectors
from exudrill.errors import ConfigError, ModelError
from exudrill.string.beam import (
    BeamDamping,
    BeamStringModel,
    Imbalance,
    Support,
    build,
    damping_coefficients,
    initial_frames,
    section_matrices,
    shear_coefficient,
    straight_reference,
)
from exudrill.string.lumped import FluidField
from exudrill.string.synthetic import UniformSection, planar_geometry
from exudrill.surface import SpeedController, TopDrive
from exudrill.torque_drag import buoyed_weight


def test_cowper_shear_coefficient_limits():
    # solid circle (Cowper 1966, Table 1): 6 (1 + nu) / (7 + 6 nu)
    assert shear_coefficient(1.0, 0.0, 0.3) == pytest.approx(6 * 1.3 / 8.8)
    # thin-walled tube: 2 (1 + nu) / (4 + 3 nu)
    assert shear_coefficient(1.0, 1.0 - 1e-9, 0.3) == pytest.approx(2 * 1.3 / 4.9, rel=1e-6)


def test_section_matrices_and_damping():
    g = planar_geometry([UniformSection(100.0)], 10.0)
    stiffness, inertia = section_matrices(g)
    area = 0.25 * np.pi * (0.127**2 - 0.1086**2)
    i_area = np.pi / 64.0 * (0.127**4 - 0.1086**4)
    assert stiffness[0, 0] == pytest.approx(207e9 * area)
    assert stiffness[0, 3] == pytest.approx(79.6e9 * 2.0 * i_area)
    assert stiffness[0, 4] == pytest.approx(207e9 * i_area)
    assert inertia[0, 0] == pytest.approx(7850.0 * 2.0 * i_area)
    assert inertia[0, 1] == pytest.approx(7850.0 * i_area)
    beta = damping_coefficients(g, BeamDamping(axial_ratio=0.02, bending_ratio=0.05,
                                               bending_frequency=2.0))
    c_axial = np.sqrt(207e9 / 7850.0)
    assert beta[0] == pytest.approx(2 * 0.02 / (np.pi * c_axial / 200.0))
    assert beta[4] == beta[5] == pytest.approx(2 * 0.05 / (4.0 * np.pi))
    assert beta[1] == beta[2] == 0.0  # no shear damping (damping_coefficients)
    with pytest.raises(ConfigError):
        BeamDamping(axial_ratio=-0.1)
    with pytest.raises(ConfigError):
        BeamDamping(bending_frequency=0.0)


def test_straight_reference_uses_md_lengths_and_frames_follow_the_path():
    g = planar_geometry([UniformSection(200.0)], 20.0, start_inclination=0.2,
                        build_rate=np.radians(8.0) / 30.0)
    positions, lengths = straight_reference(g)
    assert np.allclose(lengths, g.element_length)
    assert np.allclose(positions[:, 0], g.node_md)
    frames = initial_frames(g)
    assert np.allclose(frames[:, :, 0], g.node_tangent)
    # first frame's y axis points to the high side (against gravity)
    assert frames[0, 2, 1] < 0.0


def _strain_and_curvature(system):
    get = system.mbs.GetObjectOutputBody
    strain = np.array([get(e, exu.OutputVariableType.StrainLocal, [0.0, 0.0, 0.0])
                       for e in system.elements])
    curvature = np.array([get(e, exu.OutputVariableType.CurvatureLocal, [0.0, 0.0, 0.0])
                          for e in system.elements])
    return strain, curvature


def test_bent_initial_configuration_has_pure_curvature_and_no_axial_strain():
    """Guards the arc-length pitfall: beams of chord length would be stretched kappa^2 h^2/24."""
    kappa = np.radians(10.0) / 30.0
    g = planar_geometry([UniformSection(100.0)], 10.0, start_inclination=0.3, build_rate=kappa)
    model = BeamStringModel(g, wall_contact=False, gravity=0.0, supports=[])
    _, system = build(model)
    strain, curvature = _strain_and_curvature(system)
    assert np.max(np.abs(strain[:, :3])) < 1e-12
    assert np.allclose(np.linalg.norm(curvature, axis=1), kappa, rtol=1e-9)
    moment = system.element_outputs()[1]
    assert np.allclose(np.linalg.norm(moment[:, 1:], axis=1), g.bending_stiffness * kappa,
                       rtol=1e-9)
    # the curved reference is stress free: no moment from the well curvature
    curved = BeamStringModel(g, wall_contact=False, gravity=0.0, supports=[], reference="curved")
    _, system = build(curved)
    assert np.max(np.abs(system.element_outputs()[1])) < 1e-6 * g.bending_stiffness[0] * kappa


def test_node_weights_equal_the_buoyed_string_weight():
    g = planar_geometry([UniformSection(90.0), UniformSection(30.0, 0.1651, 0.0714)], 10.0,
                        start_inclination=0.5)
    fluid = FluidField(g.node_count, 1300.0, 1100.0)
    model = BeamStringModel(g, fluid=fluid, supports=[])
    expected = np.sum(buoyed_weight(g, 1300.0, 1100.0, buoyancy="pressure_area")
                      * g.element_length)
    assert model.node_weight().sum() == pytest.approx(expected, rel=1e-12)
    forces = model.node_forces(0.0, model.initial_coordinates(),
                               np.zeros(6 * g.node_count))
    assert forces[:, 2].sum() == pytest.approx(expected, rel=1e-9)
    fluid.density_outside[:] = 0.0
    fluid.density_inside[:] = 0.0
    fluid.changed()
    assert model.node_weight().sum() == pytest.approx(
        9.80665 * np.sum(g.linear_mass * g.element_length))


def test_block_jacobian_matches_central_differences():
    g = planar_geometry([UniformSection(100.0)], 10.0, start_inclination=1.0, friction=0.3)
    # node-local loads only: pipe-body contact and section damping couple nodes
    # (tests/unit/beam/test_body_contact.py)
    model = BeamStringModel(g, imbalances=[Imbalance(-2, 2.0, 0.05)], hole_depth=100.0,
                            damping=BeamDamping(fluid_lateral=20.0, fluid_axial=5.0,
                                                fluid_torsional=1.0), body_contact=False,
                            section_damping=False)
    rng = np.random.default_rng(3)
    q = model.initial_coordinates().reshape(-1, 6)
    low = np.array([0.0, 0.0, 1.0]) - g.node_tangent[:, 2:3] * g.node_tangent
    q[:, :3] += 0.0458 * low / np.linalg.norm(low, axis=1)[:, None] + rng.normal(0, 2e-4, (11, 3))
    q[:, 3:] += rng.normal(0.0, 0.01, (11, 3))
    qt = rng.normal(0.0, 0.05, q.shape)
    qt[:, 3] += 6.0
    model.state.speed_setpoint = 6.0
    d_q, d_qt = model.force_jacobian_blocks(0.3, q, qt)
    for k in range(6):
        for matrix, state, step in ((d_q, q, 1e-7), (d_qt, qt, 1e-6)):
            plus, minus = state.copy(), state.copy()
            plus[:, k] += step
            minus[:, k] -= step
            if state is q:
                ref = (model.node_forces(0.3, plus, qt) - model.node_forces(0.3, minus, qt))
            else:
                ref = (model.node_forces(0.3, q, plus) - model.node_forces(0.3, q, minus))
            ref /= 2.0 * step
            scale = max(np.max(np.abs(ref)), 1.0)
            assert np.max(np.abs(matrix[:, :, k] - ref)) < 1e-4 * scale
    # the matrix Exudyn gets, -(f_q df/dq + f_qt df/dqt), by one directional difference per
    # column; factors as generalized-alpha passes them at 10 ms (beta h^2, gamma h) and others
    for f_q, f_qt in ((3.90625e-5, 7.5e-3), (1.0, 0.5), (1.0, 0.0), (0.0, 1.0)):
        dense = model.jacobian_matrix(0.3, q, qt, f_q, f_qt).toarray()
        for i in range(model.node_count):
            block = dense[6 * i:6 * i + 6, 6 * i:6 * i + 6]
            reference = np.empty((6, 6))
            for k in range(6):
                step = 1e-7 / max(f_q, f_qt)
                plus, minus = (q.copy(), qt.copy()), (q.copy(), qt.copy())
                plus[0][:, k] += step * f_q
                plus[1][:, k] += step * f_qt
                minus[0][:, k] -= step * f_q
                minus[1][:, k] -= step * f_qt
                reference[:, k] = -(model.node_forces(0.3, *plus)[i]
                                    - model.node_forces(0.3, *minus)[i]) / (2.0 * step)
            assert np.max(np.abs(block - reference)) < 1e-5 * np.max(np.abs(reference))
            assert np.count_nonzero(dense[6 * i:6 * i + 6, :6 * i]) == 0
            assert np.count_nonzero(dense[6 * i:6 * i + 6, 6 * i + 6:]) == 0
    assert np.allclose(model.jacobian_matrix(0.3, q, qt, 0.0, 0.0).toarray(), 0.0)
    # the Exudyn callback hands over the residual's forces at the same state
    plain = model.jacobian_matrix(0.3, q, qt, 3.9e-5, 7.5e-3).toarray()
    reused = model.jacobian_matrix(0.3, q, qt, 3.9e-5, 7.5e-3,
                                   base_forces=model.generalized_force(0.3, q, qt)).toarray()
    assert np.array_equal(plain, reused)


def test_exudyn_callbacks_give_the_model_forces_and_jacobian():
    """The GenericODE2 user functions: forces, then the Jacobian at that state (which reuses
    the forces just computed) and at another state (which must not)."""
    g = planar_geometry([UniformSection(60.0)], 10.0, start_inclination=1.0, friction=0.3)
    model = BeamStringModel(g, damping=BeamDamping(fluid_lateral=20.0))
    _, system = build(model)
    force, jacobian = system._user_functions
    rng = np.random.default_rng(5)
    q = model.initial_coordinates() + rng.normal(0.0, 1e-3, 6 * g.node_count)
    qt = rng.normal(0.0, 0.05, q.size)
    model.state.speed_setpoint = 3.0
    for state in ((q, qt), (q + 1e-4, qt)):  # the second misses the forces' cache
        f = np.asarray(force(system.mbs, 0.2, 0, list(q), list(qt)))
        assert np.array_equal(f, model.generalized_force(0.2, q, qt))
        dense = jacobian(system.mbs, 0.2, 0, list(state[0]), list(state[1]), 3.9e-5,
                         7.5e-3).Convert2DenseMatrix()
        expected = model.jacobian_matrix(0.2, state[0], state[1], 3.9e-5, 7.5e-3).toarray()
        assert np.allclose(dense, expected, rtol=0.0, atol=1e-12 * np.max(np.abs(expected)))


def test_top_drive_torque_follows_the_pi_law():
    g = planar_geometry([UniformSection(50.0)], 10.0)
    model = BeamStringModel(g, wall_contact=False,
                            top_drive=TopDrive(controller=SpeedController(torque_limit=1e6)))
    model.state.speed_setpoint = 2.0
    model.state.theta_setpoint = 0.0
    q = model.initial_coordinates()
    qt = np.zeros_like(q)
    c = model.top_drive.controller
    # node 0 at rest, set-point 2 rad/s for 0.5 s: K_p * 2 + K_i * 1
    assert model.drive_torque(0.5, q, qt) == pytest.approx(c.proportional_gain * 2.0
                                                           + c.integral_gain * 1.0)
    # the integrator loses the windup removed by the anti-windup clamp
    model.state.windup = 0.25
    assert model.drive_torque(0.5, q, qt) == pytest.approx(c.proportional_gain * 2.0
                                                           + c.integral_gain * 0.75)
    model.state.windup = 0.0
    # the default drive saturates at its 60 kN m rating, like the lumped string's
    limited = BeamStringModel(g, wall_contact=False)
    limited.state.speed_setpoint = 2.0
    assert limited.drive_torque(0.5, q, qt) == pytest.approx(
        limited.top_drive.controller.torque_limit)
    limited.state.speed_setpoint = -2.0
    assert limited.drive_torque(0.5, q, qt) == pytest.approx(
        -limited.top_drive.controller.torque_limit)
    turned = q.copy().reshape(-1, 6)
    frames = model.frames.copy()
    twist = np.array([[1.0, 0.0, 0.0], [0.0, np.cos(0.4), -np.sin(0.4)],
                      [0.0, np.sin(0.4), np.cos(0.4)]])
    turned[0, 3:] = rotation_vectors((frames[0] @ twist)[None])[0]
    assert model.drive_torque(0.5, turned, qt) == pytest.approx(
        c.proportional_gain * 2.0 + c.integral_gain * 0.6)
    torque_model = BeamStringModel(g, wall_contact=False, top_rotation="torque",
                                   top_torque=lambda t: 100.0 * t)
    assert torque_model.drive_torque(2.0, q, qt) == pytest.approx(200.0)


def test_model_validation():
    g = planar_geometry([UniformSection(50.0)], 10.0)
    with pytest.raises(ModelError):
        BeamStringModel("geometry")
    with pytest.raises(ConfigError):
        BeamStringModel(g, top_axial="hook")
    with pytest.raises(ConfigError):
        BeamStringModel(g, top_rotation="spin")
    with pytest.raises(ConfigError):
        BeamStringModel(g, reference="bent")
    with pytest.raises(ConfigError):
        BeamStringModel(g, point_loads=np.zeros((3, 3)))
    with pytest.raises(ConfigError):
        BeamStringModel(g, imbalances=[Imbalance(20, 1.0, 0.1)])
    with pytest.raises(ConfigError):
        Imbalance(1, 0.0, 0.1)
    with pytest.raises(ModelError):
        BeamStringModel(g, fluid=FluidField(3, 1000.0))
    with pytest.raises(ConfigError, match="wall_contact=False") as error:
        BeamStringModel(g, wall_contact=False, contact=WallContact(g))  # contradictory
    assert error.value.key == "contact"
    assert BeamStringModel(g, contact=WallContact(g)).contact is not None
    model = BeamStringModel(g, supports=[Support(0)])
    with pytest.raises(ModelError):
        model.node_forces(0.0, np.zeros(12), np.zeros(12))


def test_block_moves_the_string_and_a_prescribed_torque_spins_it():
    """Vertical 100 m string hanging on the drill line, no wall contact (centred)."""
    from exudrill.string.beam import run_dynamic, solve_static
    from exudrill.surface import Drawworks, TopDrive

    g = planar_geometry([UniformSection(100.0)], 10.0)
    weight = 9.80665 * np.sum(g.linear_mass * g.element_length)
    model = BeamStringModel(g, wall_contact=False, top_rotation="torque", top_torque=500.0,
                            drawworks=Drawworks(line_stiffness=1e7, line_damping=2e5,
                                                block_mass=0.0),
                            top_drive=TopDrive(inertia=10.0))
    _, system = build(model)
    model.top_torque = 0.0
    solve_static(system)
    assert system.sensors(0.0).hook_load == pytest.approx(weight, rel=1e-6)
    model.top_torque = 500.0
    run = run_dynamic(system, 1.0, 0.01, hook_velocity_schedule=lambda t: -0.2)
    data = run.arrays()
    q, _ = system.coordinates()
    x, _ = model.configuration(q)
    rise = float(np.dot(x[0] - model.position0[0], model.tangent0[0]))
    static_stretch = weight / 1e7
    assert rise == pytest.approx(-0.2 + static_stretch, abs=5e-3)
    assert data["hook_load"][-1] == pytest.approx(weight, rel=0.02)
    # 500 N m on the string's and top drive's rotary inertia: omega ~ T t / J_total
    inertia = 10.0 + np.sum(g.polar_inertia * g.element_length)
    assert data["surface_speed"][-1] == pytest.approx(500.0 * 1.0 / inertia, rel=0.1)
    assert run.force_calls > 0 and run.wall_time > 0.0

"""Kelvin-Voigt section damping of the beam elements (exudrill.string.section_damping)."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from exudrill.contact import rotation_matrices
from exudrill.errors import ConfigError
from exudrill.string.section_damping import SectionDamping, mean_frames

LENGTHS = np.array([9.0, 9.5, 10.0, 28.0, 0.5])
N_EL = len(LENGTHS)
DAMPING = np.array([[3e6, 1e6, 1.2e6, 2e5, 4e5, 5e5],
                    [1e6, 2e5, 3e5, 1e5, 1e5, 2e5],
                    [5e6, 1e6, 1e6, 3e5, 6e5, 6e5],
                    [2e6, 4e5, 5e5, 8e4, 9e4, 1e5],
                    [4e6, 3e6, 2e6, 5e5, 7e5, 8e5]])


def model():
    return SectionDamping(LENGTHS, DAMPING)


def random_state(seed=0, rows=None):
    """Deformed element states: nodes ~L apart, rotations up to ~1 rad, relative up to ~0.3."""
    rng = np.random.default_rng(seed)
    n = len(LENGTHS) if rows is None else len(rows)
    length = LENGTHS if rows is None else LENGTHS[rows]
    base = rng.normal(size=(n, 3))
    rot_i = rotation_matrices(base)
    rot_j = rotation_matrices(base + 0.3 * rng.normal(size=(n, 3)))
    xi = rng.normal(size=(n, 3)) * 100.0
    xj = xi + length[:, None] * (rot_i[:, :, 0] + 0.05 * rng.normal(size=(n, 3)))
    return xi, xj, rot_i, rot_j


def random_velocities(seed=1, n=N_EL):
    rng = np.random.default_rng(seed)
    return tuple(rng.normal(size=(n, 3)) for _ in range(4))  # vi, vj, wi, wj


def node_power(load_i, load_j, vi, vj, wi, wj):
    return (np.einsum("mi,mi->m", load_i[:, :3], vi) + np.einsum("mi,mi->m", load_i[:, 3:], wi)
            + np.einsum("mi,mi->m", load_j[:, :3], vj) + np.einsum("mi,mi->m", load_j[:, 3:], wj))


def reference_dissipation(xi, xj, rot_i, rot_j, vi, vj, wi, wj):
    """L (N . Gamma_dot + M . K_dot), written out independently with scipy's rotations."""
    ri, rj = Rotation.from_matrix(rot_i), Rotation.from_matrix(rot_j)
    frame = (ri * Rotation.from_rotvec(0.5 * (ri.inv() * rj).as_rotvec())).as_matrix()
    w_bar = 0.5 * (wi + wj)
    gamma = np.einsum("mji,mj->mi", frame, vj - vi - np.cross(w_bar, xj - xi)) / LENGTHS[:, None]
    kappa = np.einsum("mji,mj->mi", frame, wj - wi) / LENGTHS[:, None]
    return LENGTHS * (np.sum(DAMPING[:, :3] * gamma**2, axis=1)
                      + np.sum(DAMPING[:, 3:] * kappa**2, axis=1))


def test_mean_frame_halves_the_relative_rotation():
    _, _, rot_i, rot_j = random_state()
    half = np.einsum("mji,mjk->mik", rot_i, mean_frames(rot_i, rot_j))
    np.testing.assert_allclose(half @ half, np.einsum("mji,mjk->mik", rot_i, rot_j),
                               atol=1e-12)
    # the half turn is the short one (angle <= pi / 2)
    assert np.all(np.trace(half, axis1=1, axis2=2) >= 1.0 - 1e-12)


def test_rigid_body_motion_gives_no_loads():
    xi, xj, rot_i, rot_j = random_state()
    rng = np.random.default_rng(2)
    v0 = rng.normal(size=(len(LENGTHS), 3))
    w = rng.normal(size=(len(LENGTHS), 3))
    rigid_i, rigid_j = model().pair_loads(xi, xj, rot_i, rot_j, v0 + np.cross(w, xi),
                                          v0 + np.cross(w, xj), w, w)
    # scale: the loads of a deformation rate of the same size
    vi, vj, wi, wj = random_velocities()
    load_i, _ = model().pair_loads(xi, xj, rot_i, rot_j, vi, vj, wi, wj)
    scale = np.abs(load_i).max()
    np.testing.assert_allclose(rigid_i, 0.0, atol=1e-9 * scale)
    np.testing.assert_allclose(rigid_j, 0.0, atol=1e-9 * scale)


def test_load_power_is_minus_the_dissipation():
    state = random_state()
    velocities = random_velocities()
    m = model()
    power = node_power(*m.pair_loads(*state, *velocities), *velocities)
    dissipation = reference_dissipation(*state, *velocities)
    np.testing.assert_allclose(power, -dissipation, rtol=1e-10)
    np.testing.assert_allclose(m.dissipation(*state, *velocities), dissipation, rtol=1e-10)
    assert np.all(power < 0.0)


def test_loads_are_self_equilibrated():
    xi, xj, rot_i, rot_j = random_state(3)
    load_i, load_j = model().pair_loads(xi, xj, rot_i, rot_j, *random_velocities(4))
    force_scale = np.abs(load_i[:, :3]).max()
    moment_scale = np.abs(load_i[:, 3:]).max() + force_scale * np.abs(xi).max()
    np.testing.assert_allclose(load_i[:, :3] + load_j[:, :3], 0.0, atol=1e-12 * force_scale)
    total_moment = (load_i[:, 3:] + load_j[:, 3:] + np.cross(xi, load_i[:, :3])
                    + np.cross(xj, load_j[:, :3]))
    np.testing.assert_allclose(total_moment, 0.0, atol=1e-12 * moment_scale)


def straight_elements(seed=5):
    """Undeformed straight elements along their (common) node axis."""
    rot = rotation_matrices(np.random.default_rng(seed).normal(size=(len(LENGTHS), 3)))
    xi = np.random.default_rng(seed + 1).normal(size=(len(LENGTHS), 3))
    axis = rot[:, :, 0]
    return xi, xi + LENGTHS[:, None] * axis, rot, axis


def test_axial_strain_rate_gives_a_tension_pulling_the_nodes_together():
    xi, xj, rot, axis = straight_elements()
    strain_rate = 0.02  # 1/s
    zero = np.zeros_like(xi)
    load_i, load_j = model().pair_loads(xi, xj, rot, rot, zero,
                                        strain_rate * LENGTHS[:, None] * axis, zero, zero)
    tension = DAMPING[:, 0] * strain_rate
    np.testing.assert_allclose(load_j[:, :3], -tension[:, None] * axis, rtol=1e-12)
    np.testing.assert_allclose(load_i[:, :3], tension[:, None] * axis, rtol=1e-12)
    np.testing.assert_allclose(load_i[:, 3:], 0.0, atol=1e-9 * tension.max())
    np.testing.assert_allclose(load_j[:, 3:], 0.0, atol=1e-9 * tension.max())


def test_twist_rate_gives_a_torque_opposing_the_relative_turn():
    xi, xj, rot, axis = straight_elements()
    twist_rate = 0.3  # rad/(m s)
    zero = np.zeros_like(xi)
    load_i, load_j = model().pair_loads(xi, xj, rot, rot, zero, zero, zero,
                                        twist_rate * LENGTHS[:, None] * axis)
    torque = DAMPING[:, 3] * twist_rate
    np.testing.assert_allclose(load_j[:, 3:], -torque[:, None] * axis, rtol=1e-12)
    np.testing.assert_allclose(load_i[:, 3:], torque[:, None] * axis, rtol=1e-12)
    np.testing.assert_allclose(load_i[:, :3], 0.0, atol=1e-12 * torque.max())
    np.testing.assert_allclose(load_j[:, :3], 0.0, atol=1e-12 * torque.max())


def test_gathered_rows_equal_the_rows_of_all_elements():
    rows = np.array([3, 0, 3, 4, 1, 1, 2])
    state = random_state(6)
    velocities = random_velocities(7)
    all_i, all_j = model().pair_loads(*state, *velocities, elements=slice(None))
    picked = tuple(a[rows] for a in state + velocities)
    load_i, load_j = model().pair_loads(*picked, elements=rows)
    np.testing.assert_allclose(load_i, all_i[rows], rtol=1e-14, atol=0.0)
    np.testing.assert_allclose(load_j, all_j[rows], rtol=1e-14, atol=0.0)


def test_row_count_must_match_the_selected_elements():
    with pytest.raises(ValueError, match="rows"):
        model().pair_loads(*random_state(rows=[0, 1]), *random_velocities(n=2),
                           elements=slice(None))


@pytest.mark.parametrize("length, damping, key", [
    (LENGTHS, np.where(np.eye(5, 6, dtype=bool), -1.0, DAMPING), "damping_matrix"),
    (LENGTHS, np.where(np.eye(5, 6, dtype=bool), np.nan, DAMPING), "damping_matrix"),
    (LENGTHS, DAMPING[:, :3], "damping_matrix"),
    (np.r_[LENGTHS[:-1], 0.0], DAMPING, "element_length"),
    (np.r_[-1.0, LENGTHS[1:]], DAMPING, "element_length"),
])
def test_bad_input_names_the_key(length, damping, key):
    with pytest.raises(ConfigError) as error:
        SectionDamping(length, damping)
    assert error.value.key == key


def test_from_geometry_is_beta_times_the_section_stiffness():
    pytest.importorskip("exudyn")
    from exudrill.string.beam import BeamDamping, damping_coefficients, section_matrices
    from exudrill.string.synthetic import UniformSection, planar_geometry

    geometry = planar_geometry([UniformSection(300.0), UniformSection(60.0, 0.2032, 0.0762)],
                               30.0, start_inclination=0.3, build_rate=0.0005)
    damping = BeamDamping(axial_ratio=0.02, torsional_ratio=0.03, bending_ratio=0.05)
    m = SectionDamping.from_geometry(geometry, damping)
    beta = damping_coefficients(geometry, damping)
    np.testing.assert_allclose(m.damping_matrix,
                               beta[None, :] * section_matrices(geometry)[0], rtol=1e-14)
    np.testing.assert_allclose(m.element_length, geometry.element_length, rtol=1e-14)
    assert np.all(m.damping_matrix[:, [0, 3, 4, 5]] > 0.0)
    assert np.all(m.damping_matrix[:, 1:3] == 0.0)  # shear is not damped


def test_velocity_jacobian_is_the_exact_derivative_in_node_coordinates():
    """The loads are linear in the velocities: the analytic Jacobian times node-frame velocity
    coordinates reproduces the loads (moments in the node frames) to round-off, and it is
    symmetric negative semi-definite (damping)."""
    xi, xj, rot_i, rot_j = random_state()
    rng = np.random.default_rng(4)
    coords = rng.normal(size=(N_EL, 12))  # (v_i, w_body_i, v_j, w_body_j)
    wi = np.einsum("mij,mj->mi", rot_i, coords[:, 3:6])
    wj = np.einsum("mij,mj->mi", rot_j, coords[:, 9:12])
    load_i, load_j = model().pair_loads(xi, xj, rot_i, rot_j, coords[:, :3], coords[:, 6:9],
                                        wi, wj)
    expected = np.concatenate([load_i[:, :3], np.einsum("mji,mj->mi", rot_i, load_i[:, 3:]),
                               load_j[:, :3], np.einsum("mji,mj->mi", rot_j, load_j[:, 3:])],
                              axis=1)
    jacobian = model().velocity_jacobian(xi, xj, rot_i, rot_j)
    np.testing.assert_allclose(np.einsum("mij,mj->mi", jacobian, coords), expected,
                               rtol=1e-10, atol=1e-10 * np.abs(expected).max())
    np.testing.assert_allclose(jacobian, np.swapaxes(jacobian, 1, 2),
                               atol=1e-10 * np.abs(jacobian).max())
    assert np.all(np.linalg.eigvalsh(jacobian) <= 1e-6 * np.abs(jacobian).max())
    rows = np.array([3, 0, 3])  # gathered rows use their own elements' damping
    np.testing.assert_allclose(
        model().velocity_jacobian(xi[rows], xj[rows], rot_i[rows], rot_j[rows], rows),
        jacobian[rows], rtol=1e-12)

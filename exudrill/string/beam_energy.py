"""Mechanical energy of the 3-D beam drill string, computed from the node states (plain numpy).

The energy check "only damping removes energy" needs every energy and power term of
:class:`exudrill.string.beam.BeamStringModel` written down independently of its force function
(and of Exudyn), so that the balance tests the equations and the integrator together.  All
functions take the model and the node coordinates in Exudyn's layout: 6 per node
(``NodeRigidBodyRotVecLG``), ``q = (displacement from the reference position [m], rotation
vector minus the reference rotation vector [rad])`` and ``qt = (velocity, global [m/s],
angular velocity in the node frame [rad/s])``.  Node ``n`` has the position
``x_n = X_n + q_n[:3]`` and the rotation ``R_n = exp(Theta_n + q_n[3:])`` (node frame to
global, column 0 the pipe axis).

Kinetic energy
--------------
exudyn 1.13.6's ``ObjectBeamGeometricallyExact`` has a *consistent* mass matrix (measured: the
translational blocks are ``rho A L (1/3, 1/6)``, not the lumped ``rho A L / 2`` that earlier
Exudyn versions and docs/beam_string.md sec. 2 state).  It equals, to round-off, two-point
Gauss integration of

    T_e = 1/2 int_0^L [ rho A |v(s)|^2 + w(s) . R(s) J R(s)^T w(s) ] ds                  (1)

with the velocities and global angular velocities interpolated linearly between the nodes,
``v(s) = N_i v_i + N_j v_j``, ``w(s) = N_i R_i w_i + N_j R_j w_j`` (``w`` the node-frame
angular velocity), ``J = rho diag(J_p, I, I)`` per length and the section frame on the
geodesic ``R(s) = R_i exp((s/L) log(R_i^T R_j))``.  The rotary blocks therefore depend on the
configuration (which is why Exudyn recomputes the mass matrix every step).  The zero-mass load
``ObjectGenericODE2`` of the model adds the top-drive inertia and the block mass at node 0.

The element's quadratic velocity vector is the lumped gyroscopic one, which does no power
(measured: ``qt . Q_v = 0`` to round-off), so Exudyn's equations change ``T`` by the power of
the forces *plus* ``1/2 qt^T (dM/dt) qt`` (:func:`mass_matrix_power`), a small spurious source
of the element; Lagrange's equations would carry its negative in ``Q_v``.

Strain energy
-------------
The element does not integrate the Simo-Reissner strains ``Gamma = R^T x' - e_1``,
``[K]x = R^T R'`` (Simo 1985; Simo & Vu-Quoc 1986) at quadrature points: it interpolates the
node frames along the helix of the SE(3) logarithm of their relative motion, on which both
strain measures are constant, so that one evaluation is exact (the SE(3) beam of Sonneville,
Cardona & Brüls 2014; Exudyn source ``CObjectBeamGeometricallyExact.cpp``,
``eps = (h - h0) / L``).  With

    (u, theta) = log_SE3(H_i^-1 H_j),   theta = log(R_i^T R_j),
    u = T(theta)^-T R_i^T (x_j - x_i),                                                   (2)
    T(theta)^-T = I - [theta]x / 2 + (1 - (phi/2) cot(phi/2)) [theta]x^2 / phi^2,  phi = |theta|,

the strains are ``Gamma = u / L - e_1`` and ``K = theta / L`` in the frame of node ``i``, and
the element stores (the hyperelastic energy of the geometrically exact rod, e.g. Géradin &
Cardona 2001, ch. 7; Crisfield 1997, ch. 17)

    U_e = L/2 [ (Gamma - Gamma_0) . C_Gamma (Gamma - Gamma_0) + (K - K_0) . C_K (K - K_0) ],   (3)

``C = diag(EA, kGA, kGA, GJ, EI, EI)``, measured from the strains ``Gamma_0``, ``K_0`` of the
reference configuration (zero for the model's straight reference: the curvature of the well is
real bending).  Measured against Exudyn: ``StrainLocal`` (Voigt order: ``(Gamma_x, ., ., .,
Gamma_z, Gamma_y)``), ``CurvatureLocal`` and the section forces ``N = C_Gamma (Gamma -
Gamma_0)``, ``M = C_K (K - K_0)`` agree to round-off, and the element's internal forces are
the gradient of (3) (tests/validation/test_beam_energy.py).

Potential of the loads and the wall
-----------------------------------
Gravity and buoyancy (the model's node weights ``w_n``, vertical), the model's point loads
``P_n`` and the prescribed bit force ``F_b`` along the fixed bit axis ``t_b`` are constant
loads, potential ``V = -sum (w_n e_z + P_n) . x_n + F_b t_b . x_bit`` (times the ramp factor).
The wall's smoothed penalty spring (:class:`exudrill.contact.PenaltyWall`, ``f_k = k p^2/(2s)``
below ``s``, ``k (p - s/2)`` above) has the potential

    V_c(p) = k p^3 / (6 s)  (p < s),   k (p^2/2 - s p/2 + s^2/6)  (p >= s),            (4)

with ``p = max(delta, 0)``, and acts along ``-n``.  It is conservative up to the projection of
the node on the hole axis (the axis point is taken at the node's reference md plus its axial
motion, so ``grad delta = n`` only to ``O(shift * curvature of the axis)``; exact in a
straight hole).

Dissipation and sources
-----------------------
Dissipated power (>= 0), each from the node states: the section damping
(:meth:`SectionDamping.dissipation`, whose node loads have exactly its negative power), the
fluid drag ``l (c_lat |v_perp|^2 + c_ax (v . a)^2 + c_tor w_x^2)`` (``l`` the tributary length,
``a`` the node axis), the wall's dashpot and the clip at ``N = 0``, ``(N - f_k) (v . n)``, and
wall friction, minus the power of the friction loads that act (``f_a t + f_t b`` at the node,
the moments ``r f_t t`` and ``-r f_a b`` where the contact applies them).  Sources (external
power): top-drive torque ``tau w_x,0``, drill line ``-F (v_0 . t_0)``, bit contact and bit law
``-WOB (v_bit . t_b) + tau_bit w_x,bit``, the fluid's per-length drags and bit pressure force,
imbalances ``F . v``, point moments ``M . w`` and the static solve's holding loads.  Then

    d/dt (T + U + V + V_c) = P_sources - D.

References
----------
Simo, J.C. (1985). A finite strain beam formulation. The three-dimensional dynamic problem.
    Part I. Comput. Methods Appl. Mech. Eng. 49, 55-70.
Simo, J.C., Vu-Quoc, L. (1986). A three-dimensional finite-strain rod model. Part II:
    Computational aspects. Comput. Methods Appl. Mech. Eng. 58, 79-116.
Sonneville, V., Cardona, A., Brüls, O. (2014). Geometrically exact beam finite element
    formulated on the special Euclidean group SE(3). Comput. Methods Appl. Mech. Eng. 268,
    451-474.
Géradin, M., Cardona, A. (2001). Flexible Multibody Dynamics: A Finite Element Approach.
    Wiley, Chichester.
Crisfield, M.A. (1997). Non-linear Finite Element Analysis of Solids and Structures, Vol. 2:
    Advanced Topics. Wiley, Chichester.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from ..contact import PenaltyWall, cross, rotation_matrices, rotation_vectors
from ..errors import ModelError

#: Two-point Gauss rule on [0, 1] (the quadrature of Exudyn's consistent beam mass matrix).
_GAUSS_XI = 0.5 + np.array([-0.5, 0.5]) / np.sqrt(3.0)
_GAUSS_WEIGHT = np.array([0.5, 0.5])
#: Below this angle the coefficient of (2) uses its series [rad].
_SMALL_ANGLE = 1.0e-3


# ------------------------------------------------------------------------------ input
def _states(model, q, qt=None):
    """Check ``q`` (and ``qt``) against the model; both as (n+1, 6) arrays."""
    if not all(hasattr(model, name) for name in ("geometry", "element_length", "stiffness",
                                                  "reference_position", "reference_rotation")):
        raise ModelError("model must be a BeamStringModel")
    nn = model.node_count
    out = []
    for name, value in (("q", q), ("qt", qt)):
        if value is None:
            out.append(None)
            continue
        array = np.asarray(value, dtype=float)
        if array.size != 6 * nn:
            raise ModelError(f"{name} must hold 6 coordinates for each of the {nn} nodes "
                             f"({6 * nn} values), got {array.size}")
        if not np.all(np.isfinite(array)):
            raise ModelError(f"{name} is not finite")
        out.append(array.reshape(nn, 6))
    return out


def _configuration(model, q6):
    """Node positions (n+1, 3) [m] and rotation matrices (n+1, 3, 3)."""
    return (model.reference_position + q6[:, :3],
            rotation_matrices(model.reference_rotation + q6[:, 3:]))


def _global_angular_velocity(rot, qt6):
    """Node angular velocities in global components [rad/s], (n+1, 3)."""
    return np.einsum("nij,nj->ni", rot, qt6[:, 3:])


# ------------------------------------------------------------------------------ strains
def _inverse_left_jacobian_factor(phi):
    """``(1 - (phi/2) cot(phi/2)) / phi^2`` of eq. (2), with its series for small angles."""
    phi = np.asarray(phi, dtype=float)
    small = phi < _SMALL_ANGLE
    safe = np.where(small, 1.0, phi)
    exact = (1.0 - 0.5 * safe / np.tan(0.5 * safe)) / (safe * safe)
    series = 1.0 / 12.0 + phi * phi / 720.0
    return np.where(small, series, exact)


def relative_motion(x, rot):
    """SE(3) logarithm of the relative motion of neighbouring nodes, eq. (2).

    Parameters
    ----------
    x : array_like, shape (n+1, 3)
        Node positions [m].
    rot : array_like, shape (n+1, 3, 3)
        Node rotation matrices.

    Returns
    -------
    u : numpy.ndarray, shape (n, 3)
        Translational part in the frame of the element's first node [m] (``L e_1`` for a
        straight unstrained element of length ``L``; the arc length along the helix).
    theta : numpy.ndarray, shape (n, 3)
        Relative rotation vector ``log(R_i^T R_j)`` [rad].
    """
    x = np.asarray(x, dtype=float)
    rot = np.asarray(rot, dtype=float)
    relative = np.matmul(np.swapaxes(rot[:-1], 1, 2), rot[1:])
    theta = rotation_vectors(relative)
    d = np.einsum("nji,nj->ni", rot[:-1], x[1:] - x[:-1])
    c = _inverse_left_jacobian_factor(np.linalg.norm(theta, axis=1))
    t_d = cross(theta, d)
    u = d - 0.5 * t_d + c[:, None] * cross(theta, t_d)
    return u, theta


def element_strains(model, q):
    """Strains of every element relative to the reference configuration, eq. (2)-(3).

    Parameters
    ----------
    model : BeamStringModel
    q : array_like, shape (6 (n+1),) or (n+1, 6)
        Coordinates [m, rad].

    Returns
    -------
    gamma : numpy.ndarray, shape (n, 3)
        ``Gamma - Gamma_0``: axial strain and the shear strains (y, z) [-].
    kappa : numpy.ndarray, shape (n, 3)
        ``K - K_0``: twist and bending curvatures (y, z) [1/m].
    """
    (q6,) = _states(model, q)[:1]
    length = np.asarray(model.element_length, dtype=float)[:, None]
    u, theta = relative_motion(*_configuration(model, q6))
    u0, theta0 = _reference_motion(model)
    return (u - u0) / length, (theta - theta0) / length


def _reference_motion(model):
    """``(u, theta)`` of the reference configuration (cached on the model)."""
    cached = model.__dict__.get("_energy_reference_motion")
    if cached is None:
        rot = rotation_matrices(model.reference_rotation)
        cached = relative_motion(model.reference_position, rot)
        model.__dict__["_energy_reference_motion"] = cached
    return cached


def element_strain_energy(model, q) -> np.ndarray:
    """Strain energy of every element, eq. (3) [J], shape (n,)."""
    gamma, kappa = element_strains(model, q)
    c = np.asarray(model.stiffness, dtype=float)
    length = np.asarray(model.element_length, dtype=float)
    return 0.5 * length * (np.einsum("ni,ni,ni->n", c[:, :3], gamma, gamma)
                           + np.einsum("ni,ni,ni->n", c[:, 3:], kappa, kappa))


def strain_energy(model, q) -> float:
    """Strain energy of the whole string, the sum of eq. (3) [J]."""
    return float(np.sum(element_strain_energy(model, q)))


# ------------------------------------------------------------------------------ kinetic
def _extra_masses(model):
    """Block mass [kg] and top-drive inertia [kg m^2] on node 0 (the load GenericODE2's mass,
    as :class:`BeamStringSystem` builds it)."""
    block = inertia = 0.0
    if model.top_has_drive:
        if model.top_drive.inertia > 0.0 and model.top_rotation in ("speed", "torque"):
            inertia = float(model.top_drive.inertia)
        if model.has_block and model.drawworks.block_mass > 0.0:
            block = float(model.drawworks.block_mass)
    return block, inertia


def kinetic_energy(model, q, qt) -> float:
    """Kinetic energy of the string with Exudyn's consistent beam mass, eq. (1) [J].

    Parameters
    ----------
    model : BeamStringModel
    q, qt : array_like, shape (6 (n+1),) or (n+1, 6)
        Coordinates [m, rad] and velocities [m/s, rad/s in the node frames].

    Returns
    -------
    float
        Translational and rotary energy of the beams plus the block and the top drive [J].
    """
    q6, qt6 = _states(model, q, qt)
    _, rot = _configuration(model, q6)
    length = np.asarray(model.element_length, dtype=float)
    mass = np.asarray(model.geometry.linear_mass, dtype=float)
    inertia = np.asarray(model.inertia, dtype=float)  # rho (J_p, I, I) per length [kg m]
    v = qt6[:, :3]
    w = _global_angular_velocity(rot, qt6)
    theta = rotation_vectors(np.matmul(np.swapaxes(rot[:-1], 1, 2), rot[1:]))
    energy = 0.0
    for xi, weight in zip(_GAUSS_XI, _GAUSS_WEIGHT, strict=True):
        v_g = (1.0 - xi) * v[:-1] + xi * v[1:]
        w_g = (1.0 - xi) * w[:-1] + xi * w[1:]
        frame = np.matmul(rot[:-1], rotation_matrices(xi * theta))
        w_local = np.einsum("nji,nj->ni", frame, w_g)
        density = mass * np.einsum("ni,ni->n", v_g, v_g) + np.einsum(
            "ni,ni,ni->n", inertia, w_local, w_local)
        energy += weight * float(np.sum(length * density))
    block, drive = _extra_masses(model)
    energy += block * float(v[0] @ v[0]) + drive * qt6[0, 3] ** 2
    return 0.5 * energy


def advance(model, q, qt, step) -> np.ndarray:
    """Coordinates after moving with constant velocities for ``step`` [s] on the Lie group:
    ``x + h v`` and ``R exp(h w)`` (``w`` in the node frame).  Returns shape (n+1, 6)."""
    q6, qt6 = _states(model, q, qt)
    _, rot = _configuration(model, q6)
    out = q6.copy()
    out[:, :3] += step * qt6[:, :3]
    turned = np.matmul(rot, rotation_matrices(step * qt6[:, 3:]))
    out[:, 3:] = rotation_vectors(turned) - model.reference_rotation
    return out


def mass_matrix_power(model, q, qt, *, step=None) -> float:
    """``1/2 qt^T (dM/dt) qt`` of the configuration-dependent beam mass [W].

    Exudyn's quadratic velocity vector of the beam is the lumped gyroscopic one and does no
    power (measured: ``qt . Q_v`` is zero to round-off), while its consistent rotary mass
    changes with the relative rotation of the nodes; the equations of motion then change the
    kinetic energy by ``qt . F + 1/2 qt^T (dM/dt) qt``: this term is a spurious source of the
    element (the Lagrangian equations would hold ``-1/2 qt^T (dM/dt) qt`` in their quadratic
    velocity vector).  Central difference of :func:`kinetic_energy` along the motion at
    fixed velocities.

    Parameters
    ----------
    model : BeamStringModel
    q, qt : array_like
        Coordinates and velocities.
    step : float, optional
        Difference step [s]; default ``1e-6 / max(|w|, 1 rad/s)``.
    """
    q6, qt6 = _states(model, q, qt)
    if step is None:
        step = 1.0e-6 / max(float(np.max(np.abs(qt6[:, 3:]))), 1.0)
    forward = kinetic_energy(model, advance(model, q6, qt6, step), qt6)
    backward = kinetic_energy(model, advance(model, q6, qt6, -step), qt6)
    return (forward - backward) / (2.0 * step)


# ------------------------------------------------------------------------------ potentials
def load_potential(model, q, t=None) -> float:
    """Potential of the constant loads: weights (gravity and buoyancy), point loads and the
    prescribed bit force [J] (zero at the global origin).

    Parameters
    ----------
    model : BeamStringModel
    q : array_like
        Coordinates.
    t : float, optional
        Time [s] for the model's load ramp (default: the ramp is complete).
    """
    (q6,) = _states(model, q)[:1]
    x = model.reference_position + q6[:, :3]
    factor = 1.0 if t is None else model.load_factor(t)
    load = np.zeros_like(x)
    load[:, 2] = model.node_weight()  # down in north-east-down
    load += model.point_loads
    potential = -float(np.sum(load * x))
    potential += model.bit_force * float(model.tangent0[-1] @ x[-1])
    return factor * potential


def penalty_potential(wall: PenaltyWall, penetration, index=None) -> np.ndarray:
    """Potential of the smoothed penalty spring, eq. (4) [J], per contact point.

    Parameters
    ----------
    wall : PenaltyWall
    penetration : array_like
        ``delta`` [m], positive into the wall.
    index : array_like of int, optional
        Entries of the wall's per-node stiffness.
    """
    k = np.asarray(wall.stiffness, dtype=float)
    if index is not None and k.ndim:
        k = np.take(k, index)
    s = float(wall.transition)
    p = np.maximum(np.asarray(penetration, dtype=float), 0.0)
    if s <= 0.0:
        return 0.5 * k * p * p
    return np.where(p < s, k * p**3 / (6.0 * s), k * (0.5 * p * p - 0.5 * s * p + s * s / 6.0))


def _elastic_wall_force(wall: PenaltyWall, penetration) -> np.ndarray:
    """Spring part ``f_k`` of the normal force [N] (the derivative of eq. 4)."""
    k = np.asarray(wall.stiffness, dtype=float)
    s = float(wall.transition)
    p = np.maximum(np.asarray(penetration, dtype=float), 0.0)
    if s <= 0.0:
        return k * p
    return np.where(p < s, 0.5 * k * p * p / s, k * (p - 0.5 * s))


def _wall(model) -> PenaltyWall:
    wall = model.contact.wall
    if not isinstance(wall, PenaltyWall):
        raise ModelError(f"the wall law {type(wall).__name__} has no known potential; the energy "
                         f"needs a PenaltyWall (model.contact.wall)")
    return wall


def contact_potential(model, q) -> float:
    """Potential of the wall's penalty springs at all nodes, eq. (4) [J] (0 without contact)."""
    (q6,) = _states(model, q)[:1]
    if model.contact is None:
        return 0.0
    state = model.contact_state(q6)
    return float(np.sum(penalty_potential(_wall(model), state.penetration)))


# ------------------------------------------------------------------------------ powers
class _PowerTerms:
    """Named power terms [W] with their sum."""

    @property
    def total(self) -> float:
        return float(sum(asdict(self).values()))

    def as_dict(self) -> dict:
        return asdict(self)


@dataclass(frozen=True)
class Dissipation(_PowerTerms):
    """Dissipated power by mechanism [W] (each >= 0 for the laws of the model)."""

    section: float = 0.0
    fluid: float = 0.0
    contact: float = 0.0
    friction: float = 0.0


@dataclass(frozen=True)
class SourcePower(_PowerTerms):
    """Power of the loads that are neither potential nor dissipative [W] (into the string)."""

    motor: float = 0.0
    hook: float = 0.0
    bit: float = 0.0
    fluid: float = 0.0
    imbalance: float = 0.0
    moments: float = 0.0
    holding: float = 0.0


def section_damping_power(model, q, qt) -> float:
    """Power dissipated by the section damping (``section_damping=True``) [W]."""
    q6, qt6 = _states(model, q, qt)
    if model.section_damping is None:
        return 0.0
    x, rot = _configuration(model, q6)
    w = _global_angular_velocity(rot, qt6)
    v = qt6[:, :3]
    return float(np.sum(model.section_damping.dissipation(
        x[:-1], x[1:], rot[:-1], rot[1:], v[:-1], v[1:], w[:-1], w[1:])))


def fluid_damping_power(model, q, qt) -> float:
    """Power dissipated by the viscous fluid drag of :class:`BeamDamping` [W]."""
    q6, qt6 = _states(model, q, qt)
    d = model.damping
    _, rot = _configuration(model, q6)
    axis = rot[:, :, 0]
    v = qt6[:, :3]
    axial = np.einsum("ni,ni->n", v, axis)
    lateral = v - axial[:, None] * axis
    per_node = (d.fluid_lateral * np.einsum("ni,ni->n", lateral, lateral)
                + d.fluid_axial * axial * axial + d.fluid_torsional * qt6[:, 3] ** 2)
    return float(np.sum(model.tributary * per_node))


def wall_powers(model, q, qt):
    """Dissipation in the wall's dashpot and in wall friction at the nodes [W].

    Returns
    -------
    contact, friction : float
        ``sum (N - f_k) (v . n)`` and minus the power of the friction loads that act.
    """
    q6, qt6 = _states(model, q, qt)
    if model.contact is None:
        return 0.0, 0.0
    c = model.contact
    _, rot = _configuration(model, q6)
    state = model.contact_state(q6, qt6)
    v = qt6[:, :3]
    w = _global_angular_velocity(rot, qt6)
    normal, tangent = state.normal, state.tangent
    b = cross(tangent, normal)
    elastic = _elastic_wall_force(_wall(model), state.penetration)
    contact = float(np.sum((state.normal_force - elastic) * np.einsum("ni,ni->n", v, normal)))
    r = c.contact_radius
    f_a, f_t = state.friction_axial, state.friction_tangential
    power = f_a * np.einsum("ni,ni->n", v, tangent)
    if c.lateral_friction:
        power += f_t * np.einsum("ni,ni->n", v, b)
    if c.friction_torque:
        power += r * f_t * np.einsum("ni,ni->n", w, tangent)
    if c.axial_friction_moment:
        power -= r * f_a * np.einsum("ni,ni->n", w, b)
    return contact, -float(np.sum(power))


def dissipation(model, q, qt) -> Dissipation:
    """All dissipated powers of the string [W]."""
    contact, friction = wall_powers(model, q, qt)
    return Dissipation(section=section_damping_power(model, q, qt),
                       fluid=fluid_damping_power(model, q, qt), contact=contact,
                       friction=friction)


def source_power(model, t, q, qt) -> SourcePower:
    """Power of the drive, line, bit, fluid and other non-potential loads [W] at time ``t``."""
    q6, qt6 = _states(model, q, qt)
    x, rot = _configuration(model, q6)
    v = qt6[:, :3]
    factor = model.load_factor(t)
    motor = hook = bit = 0.0
    if model.top_has_drive:
        if model.top_axial == "block":
            hook = -model.line_force(t, q6, qt6) * float(v[0] @ model.tangent0[0])
        if model.top_rotation in ("speed", "torque"):
            motor = model.drive_torque(t, q6, qt6) * qt6[0, 3]
    bit_speed = float(v[-1] @ model.tangent0[-1])
    if np.isfinite(model.state.bottom_md):
        pen, rate = model.bit_penetration(q6, qt6)
        wob = float(np.asarray(model.bottom_contact.force(np.array([pen]),
                                                          np.array([rate]))[0])[0])
        torque = float(np.asarray(model.bit_law.evaluate(np.array([wob]),
                                                         qt6[-1:, 3]).torque)[0])
        bit = -wob * bit_speed + torque * qt6[-1, 3]
    bit -= factor * model.bit_torque * qt6[-1, 3]
    f = model.fluid
    axis = rot[:, :, 0]
    fluid = float(np.sum(model.tributary * (
        f.axial_drag_per_length * np.einsum("ni,ni->n", v, axis)
        + f.torque_drag_per_length * qt6[:, 3]))) - f.bit_pressure_force * bit_speed
    w = _global_angular_velocity(rot, qt6)
    imbalance = 0.0
    for item in model.imbalances:
        node = item.node % model.node_count
        r = rot[node] @ (item.eccentricity * np.array([0.0, np.cos(item.phase),
                                                       np.sin(item.phase)]))
        force = item.mass * (float(w[node] @ w[node]) * r - float(w[node] @ r) * w[node])
        imbalance += factor * float(force @ v[node])
    moments = factor * float(np.sum(model.point_moments * w))
    holding = (1.0 - factor) * float(np.sum(model.holding_loads * qt6)) if factor < 1.0 else 0.0
    return SourcePower(motor=float(motor), hook=float(hook), bit=float(bit), fluid=fluid,
                       imbalance=imbalance, moments=moments, holding=holding)


# ------------------------------------------------------------------------------ summary
@dataclass(frozen=True)
class MechanicalEnergy:
    """Energy of the string by kind [J]."""

    kinetic: float
    strain: float
    loads: float
    contact: float

    @property
    def total(self) -> float:
        return self.kinetic + self.strain + self.loads + self.contact

    def as_dict(self) -> dict:
        return asdict(self)


def mechanical_energy(model, q, qt, t=None) -> MechanicalEnergy:
    """Kinetic, strain, load and wall-contact energy of the string [J]."""
    return MechanicalEnergy(kinetic=kinetic_energy(model, q, qt), strain=strain_energy(model, q),
                            loads=load_potential(model, q, t), contact=contact_potential(model, q))


def unaccounted_terms(model) -> tuple:
    """Loads of the model that the energy functions do not cover (empty: the balance is
    complete): the pipe-body contact between the nodes, a prescribed static slip, and load
    ramps (their potential is time dependent while they ramp)."""
    terms = []
    if model.body_contact is not None:
        terms.append("body_contact")
    if model.static_slip is not None:
        terms.append("static_slip")
    if model.ramp_time > 0.0:
        terms.append("ramp_time")
    return tuple(terms)


class BeamEnergyBudget:
    """Energy balance of a beam-string run, integrated over the accepted steps.

    ``E = T + U + V + V_c`` (:func:`mechanical_energy`) changes by the work of the sources
    (:func:`source_power`, and the element's spurious :func:`mass_matrix_power`) minus the
    dissipated work (:func:`dissipation`); every power is integrated with the trapezoidal rule
    between the recorded states, so the residual of an exact run is the quadrature error,
    ``O(dt^2)``.

    Parameters
    ----------
    model : BeamStringModel

    Raises
    ------
    ModelError
        If the model has loads the balance does not cover (:func:`unaccounted_terms`).
    """

    DISSIPATION = ("section", "fluid", "contact", "friction")
    SOURCES = ("motor", "hook", "bit", "fluid", "imbalance", "moments", "holding")

    def __init__(self, model):
        missing = unaccounted_terms(model)
        if missing:
            raise ModelError(f"the beam energy balance does not cover: {', '.join(missing)}")
        self.model = model
        self.time = []
        #: :class:`MechanicalEnergy` of every record.
        self.terms = []
        self.energy = []
        self.dissipated = []
        self.source_work = []
        #: Work per term since the start [J]: dissipated (positive) by mechanism, done by
        #: each source, and ``mass_matrix`` (:func:`mass_matrix_power`).
        self.work = {}
        self._last = None

    def _powers(self, t, q, qt) -> dict:
        loss = dissipation(self.model, q, qt).as_dict()
        gain = source_power(self.model, t, q, qt).as_dict()
        powers = {f"dissipated_{key}": loss[key] for key in self.DISSIPATION}
        powers.update({f"source_{key}": gain[key] for key in self.SOURCES})
        powers["mass_matrix"] = mass_matrix_power(self.model, q, qt)
        return powers

    def start(self, t, q, qt):
        """Record the initial state: time [s], coordinates and velocities."""
        powers = self._powers(t, q, qt)
        self.time[:] = [float(t)]
        self.terms[:] = [mechanical_energy(self.model, q, qt, t)]
        self.energy[:] = [self.terms[0].total]
        self.dissipated[:] = [0.0]
        self.source_work[:] = [0.0]
        self.work = dict.fromkeys(powers, 0.0)
        self._last = (float(t), powers)

    def update(self, t, q, qt):
        """Add the state at the end of an accepted step."""
        if self._last is None:
            raise ModelError("BeamEnergyBudget.update needs start() first")
        last_t, last = self._last
        powers = self._powers(t, q, qt)
        dt = float(t) - last_t
        for key, value in powers.items():
            self.work[key] += 0.5 * dt * (last[key] + value)
        self.time.append(float(t))
        self.terms.append(mechanical_energy(self.model, q, qt, t))
        self.energy.append(self.terms[-1].total)
        self.dissipated.append(sum(v for k, v in self.work.items()
                                   if k.startswith("dissipated_")))
        self.source_work.append(sum(v for k, v in self.work.items()
                                    if not k.startswith("dissipated_")))
        self._last = (float(t), powers)

    def exchanged(self) -> float:
        """The energy scale of the run: the largest swing of one kind of energy [J]."""
        return max(float(np.ptp([getattr(e, name) for e in self.terms]))
                   for name in ("kinetic", "strain", "loads", "contact"))

    def residual(self) -> np.ndarray:
        """``E(t) + W_dissipated(t) - W_sources(t) - E(0)`` at every record [J]."""
        return (np.asarray(self.energy) + np.asarray(self.dissipated)
                - np.asarray(self.source_work) - self.energy[0])


# ------------------------------------------------------------------------------ coupled runs
#: Terms of :func:`coupling_powers`: the lumped budget's (``exudrill.coupling.EnergyBudget``)
#: first, then the beam-only ones.
COUPLING_TERMS = ("motor", "hook", "gravity", "friction", "bit", "fluid", "damping",
                  "wall", "imbalance", "mass_matrix")


def coupling_unaccounted(model) -> tuple:
    """Loads of the model that :func:`coupling_powers` does not cover (empty: complete).

    :func:`unaccounted_terms` less the load ramp (gravity is a power here, so a ramp is
    allowed), plus the loads the coupled facade never leaves set but a user might: point
    loads and moments, the prescribed bit force and the static start's holding loads (their
    power is not among the terms).
    """
    terms = [name for name in unaccounted_terms(model) if name != "ramp_time"]
    if np.any(model.point_loads):
        terms.append("point_loads")
    if np.any(model.point_moments):
        terms.append("point_moments")
    if model.bit_force:
        terms.append("bit_force")
    if np.any(model.holding_loads):
        terms.append("holding_loads")
    return tuple(terms)


def coupling_powers(model, t, q, qt) -> tuple[dict, float]:
    """Powers of the coupled run's terms [W] and the energy ``T + U + V_c`` [J].

    The split for a coupled run (``exudrill.coupling.BeamCouplingBudget``), where the
    hydraulics rewrites the mud densities -- and with them the node weights -- at every
    exchange: gravity and buoyancy are a power ``sum_n f w_n v_n,z`` (``f`` the load ramp;
    ``w_n`` the buoyed weight, block included, positive down in north-east-down), not the
    potential :func:`load_potential`, which would jump at every update.  The energy is the
    kinetic, strain and wall-spring energy (the wall's elastic normal force is conservative,
    its dashpot is the ``wall`` power).

    Terms, in the lumped budget's names where they correspond (``exudrill.coupling.
    EnergyBudget``): ``motor``, ``hook`` (the whole drill-line force, its damper included, as
    the lumped budget counts it), ``gravity``, ``friction`` (minus the wall-friction
    dissipation), ``bit`` (bit-rock contact, bit law and prescribed bit torque), ``fluid``
    (the hydraulics' drags and bit pressure force), ``damping`` (minus the section and viscous
    fluid-drag dissipation: the lumped budget's structural and fluid damping, line damper
    excluded); beam-only: ``wall`` (minus the dashpot and the clip at ``N = 0``),
    ``imbalance`` (mass imbalances) and ``mass_matrix`` (:func:`mass_matrix_power`, the
    element's spurious source).

    Parameters
    ----------
    model : BeamStringModel
    t : float
        Time [s].
    q, qt : array_like
        Node coordinates and velocities in Exudyn's layout (module docstring).

    Returns
    -------
    powers : dict
        Power of each :data:`COUPLING_TERMS` entry [W], positive into the string.
    energy : float
        ``T + U + V_c`` [J].

    Raises
    ------
    ModelError
        If the model has loads the split does not cover (:func:`coupling_unaccounted`).
    """
    missing = coupling_unaccounted(model)
    if missing:
        raise ModelError(f"the coupled beam energy budget does not cover: {', '.join(missing)}")
    q6, qt6 = _states(model, q, qt)
    loss = dissipation(model, q6, qt6)
    gain = source_power(model, t, q6, qt6)
    factor = model.load_factor(t)
    gravity = factor * float(model.node_weight() @ qt6[:, 2])
    powers = {"motor": gain.motor, "hook": gain.hook, "gravity": gravity,
              "friction": -loss.friction, "bit": gain.bit, "fluid": gain.fluid,
              "damping": -(loss.section + loss.fluid), "wall": -loss.contact,
              "imbalance": gain.imbalance, "mass_matrix": mass_matrix_power(model, q6, qt6)}
    energy = (kinetic_energy(model, q6, qt6) + strain_energy(model, q6)
              + contact_potential(model, q6))
    return powers, energy

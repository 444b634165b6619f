"""Kelvin-Voigt (strain-rate) section damping of 2-node geometrically exact beam elements.

exudyn 1.13.6's ``ObjectBeamGeometricallyExact`` ignores ``BeamSection.dampingMatrix``, so the
stiffness-proportional section damping of :mod:`exudrill.string.beam` is applied here as node
loads, computed from the node states in plain numpy (vectorised over element rows).

Kinematics
----------
A Simo-Reissner element between nodes ``i`` and ``j`` (positions ``x``, rotations ``R``,
linear interpolation of position and of rotation, ``R(s) = R_i exp(s/L log(R_i^T R_j))``)
has the material strains ``Gamma = R^T x' - e_1`` and curvature ``K`` with
``[K]x = R^T R'`` (Simo & Vu-Quoc 1986).  They are evaluated once per element, at the
midpoint, in the mean frame (the mean rotation of Crisfield 1997; the interpolated rotation
at ``s = L/2``)

    R_m = R_i exp(theta / 2),    theta = log(R_i^T R_j),                              (1)

with ``dx = x_j - x_i``, ``dv = v_j - v_i``, ``dw = w_j - w_i`` (global components), their
rates are

    Gamma_dot = R_m^T [dv - w_bar x dx] / L,   w_bar = (w_i + w_j) / 2,               (2)
    K_dot     = R_m^T dw / L.                                                         (3)

(2) is the rate of ``R_m^T dx / L`` with the mean frame's spin approximated by ``w_bar``; (3)
equals ``theta_dot / L`` up to ``O(|theta|^2)``, because the linear terms of the tangent map
of ``exp`` cancel in the mean frame.  Both vanish exactly for any rigid-body motion
(``w_i = w_j = w``, ``dv = w x dx``): they are objective.

Resultants and node loads
-------------------------
With the diagonal section damping ``D = diag(D_Gamma, D_K)`` (Kelvin-Voigt, in the frame
``R_m``) the resultants are ``N = D_Gamma Gamma_dot``, ``M = D_K K_dot`` and the element
dissipates ``P = L (N . Gamma_dot + M . K_dot) >= 0``.  With ``f = R_m N``, ``m = R_m M`` and
the cyclic identity ``f . (w_bar x dx) = w_bar . (dx x f)``,

    P = f . (v_j - v_i) + m . (w_j - w_i) - (w_i + w_j) . (dx x f) / 2,

so the node loads whose power is exactly ``-P`` (virtual power) are

    F_i = +f,   F_j = -f,   M_i = +m + c,   M_j = -m + c,   c = (dx x f) / 2.          (4)

They are self-equilibrated: ``F_i + F_j = 0`` and, about the origin,
``M_i + M_j + x_i x F_i + x_j x F_j = 2c - dx x f = 0``.  A stretched element (``N_1 > 0``)
pulls node ``j`` back toward ``i``; a twisted one resists the relative turn.  ``R_m`` is
taken at the current state, so the power balance holds exactly at every evaluation.

References
----------
Simo, J.C., Vu-Quoc, L. (1986). A three-dimensional finite-strain rod model. Part II:
    Computational aspects. Comput. Methods Appl. Mech. Eng. 58, 79-116.
Crisfield, M.A. (1997). Non-linear Finite Element Analysis of Solids and Structures, Vol. 2:
    Advanced Topics. Wiley, Chichester.
"""

from __future__ import annotations

import numpy as np

from ..contact import cross as _cross
from ..contact import rotation_matrices, rotation_vectors
from ..errors import ConfigError


def mean_frames(rot_i, rot_j) -> np.ndarray:
    """Mean rotation of node pairs, eq. (1): ``R_i exp(log(R_i^T R_j) / 2)``, shape (m, 3, 3).

    Parameters
    ----------
    rot_i, rot_j : array_like, shape (m, 3, 3)
        Node rotation matrices (node frame to global).
    """
    rot_i = np.asarray(rot_i, dtype=float)
    relative = np.matmul(np.swapaxes(rot_i, 1, 2), rot_j)
    return np.matmul(rot_i, rotation_matrices(0.5 * rotation_vectors(relative)))


class SectionDamping:
    """Kelvin-Voigt section damping of 2-node geometrically exact beams, eqs. (1)-(4).

    Parameters
    ----------
    element_length : array_like, shape (n_el,)
        Reference (unstressed) element lengths [m], > 0.
    damping_matrix : array_like, shape (n_el, 6)
        Diagonal of the section damping per element, ``(D_axial, D_shear_y, D_shear_z)``
        [N s] and ``(D_torsion, D_bend_y, D_bend_z)`` [N m^2 s], >= 0, in the element frame
        (x = pipe axis).

    Raises
    ------
    ConfigError
        Non-positive lengths or negative damping (key ``element_length`` /
        ``damping_matrix``), or mismatched shapes.
    """

    def __init__(self, element_length, damping_matrix):
        length = np.asarray(element_length, dtype=float)
        damping = np.asarray(damping_matrix, dtype=float)
        if length.ndim != 1 or not np.all(np.isfinite(length) & (length > 0.0)):
            raise ConfigError("element lengths must be a 1-D array of finite values > 0 m",
                              key="element_length")
        if damping.shape != (length.size, 6):
            raise ConfigError(f"damping matrix must have shape ({length.size}, 6), got "
                              f"{damping.shape}", key="damping_matrix")
        if not np.all(np.isfinite(damping) & (damping >= 0.0)):
            raise ConfigError("section damping must be finite and >= 0",
                              key="damping_matrix")
        self.element_length = length
        self.damping_matrix = damping

    @classmethod
    def from_geometry(cls, geometry, damping) -> SectionDamping:
        """The damping of :mod:`exudrill.string.beam`: ``D = beta C`` per element.

        Parameters
        ----------
        geometry : StringGeometry
        damping : BeamDamping
            Gives ``beta`` [s] per strain component (``damping_coefficients``); ``C`` is the
            section stiffness ``(EA, kGA, kGA, GJ, EI, EI)`` (``section_matrices``) and the
            lengths are those of ``straight_reference`` (the beam lengths).
        """
        # imported here: beam.py imports this module (and exudyn)
        from .beam import damping_coefficients, section_matrices, straight_reference

        stiffness = section_matrices(geometry)[0]
        beta = damping_coefficients(geometry, damping)
        return cls(straight_reference(geometry)[1], beta[None, :] * stiffness)

    def _rows(self, elements):
        if isinstance(elements, slice):
            return self.element_length[elements], self.damping_matrix[elements]
        index = np.asarray(elements, dtype=np.intp)
        return np.take(self.element_length, index), np.take(self.damping_matrix, index, axis=0)

    def strain_rates(self, xi, xj, rot_i, rot_j, vi, vj, wi, wj, elements=slice(None)):
        """Strain rates (2)-(3) in the mean frame, mean frames and lengths of element rows.

        Parameters are those of :meth:`pair_loads`.

        Returns
        -------
        gamma_dot : numpy.ndarray, shape (m, 3)
            Translational strain rate (axial, shear y, shear z) [1/s].
        kappa_dot : numpy.ndarray, shape (m, 3)
            Twist and curvature rates [1/(m s)].
        frame : numpy.ndarray, shape (m, 3, 3)
            Mean frames ``R_m``.
        length : numpy.ndarray, shape (m,)
            [m].
        coefficients : numpy.ndarray, shape (m, 6)
            Section damping of the rows.
        """
        length, coefficients = self._rows(elements)
        xi = np.asarray(xi, dtype=float)
        if length.shape[0] != xi.shape[0]:
            raise ValueError(f"{xi.shape[0]} rows but {length.shape[0]} elements selected")
        frame = mean_frames(rot_i, rot_j)
        dx = np.asarray(xj, dtype=float) - xi
        w_bar = 0.5 * (np.asarray(wi, dtype=float) + wj)
        inv_l = 1.0 / length[:, None]
        rate = (np.asarray(vj, dtype=float) - vi - _cross(w_bar, dx)) * inv_l
        spin = (np.asarray(wj, dtype=float) - wi) * inv_l
        gamma_dot = np.einsum("mji,mj->mi", frame, rate)
        kappa_dot = np.einsum("mji,mj->mi", frame, spin)
        return gamma_dot, kappa_dot, frame, length, coefficients

    def pair_loads(self, xi, xj, rot_i, rot_j, vi, vj, wi, wj, elements=slice(None)):
        """Node loads (4) of the section damping of element rows.

        Parameters
        ----------
        xi, xj : array_like, shape (m, 3)
            Node positions, global [m].
        rot_i, rot_j : array_like, shape (m, 3, 3)
            Node rotation matrices (columns: node axes in global components, column 0 the
            pipe axis).
        vi, vj : array_like, shape (m, 3)
            Node velocities, global [m/s].
        wi, wj : array_like, shape (m, 3)
            Node angular velocities in **global** components [rad/s] (a
            ``NodeRigidBodyRotVecLG`` gives them in the node frame: ``w = R w_body``).
        elements : array_like of int, shape (m,), or slice
            Element of each row (may repeat), or ``slice(None)`` for all elements in order.

        Returns
        -------
        load_i, load_j : numpy.ndarray, shape (m, 6)
            Global force [N] (columns 0-2) and moment [N m] (columns 3-5) on node i / j.
        """
        gamma_dot, kappa_dot, frame, _, d = self.strain_rates(xi, xj, rot_i, rot_j, vi, vj,
                                                              wi, wj, elements)
        force = np.einsum("mij,mj->mi", frame, d[:, :3] * gamma_dot)
        moment = np.einsum("mij,mj->mi", frame, d[:, 3:] * kappa_dot)
        # the w_bar term of (2): each node carries half the couple of the two forces
        couple = 0.5 * _cross(np.asarray(xj, dtype=float) - xi, force)
        load_i = np.concatenate([force, moment + couple], axis=1)
        load_j = np.concatenate([-force, couple - moment], axis=1)
        return load_i, load_j

    def velocity_jacobian(self, xi, xj, rot_i, rot_j, elements=slice(None)) -> np.ndarray:
        """Derivative of the node loads (4) by the node velocities, in node coordinates.

        The loads are linear in the velocities: with ``u = (v_i, w_i, v_j, w_j)`` (global)
        the strain rates (2)-(3) are ``(Gamma_dot, K_dot) = B_u u / L``,

            B_u = R_m^T [[-I, [dx]x/2, I, [dx]x/2],
                         [ 0,  -I,     0,  I     ]],

        and (4) is ``-B_u^T D B_u u / L`` (its power is ``-P``).  In the coordinates of a
        ``NodeRigidBodyRotVecLG`` (angular velocity and moment in the node frame,
        ``w = R w_body``) ``B = B_u diag(I, R_i, I, R_j)`` and the Jacobian is
        ``-B^T D B / L``.  The frames and ``dx`` are held fixed: the derivative by the
        coordinates (of order ``D |w|``) is left out, a modified-Newton approximation.

        Parameters are those of :meth:`pair_loads` without the velocities.

        Returns
        -------
        numpy.ndarray, shape (m, 12, 12)
            Rows: force, node-frame moment on node i, then j; columns: the velocity
            coordinates ``(v_i, w_body_i, v_j, w_body_j)`` [N s/m, N s, N m s].
        """
        length, d = self._rows(elements)
        xi = np.asarray(xi, dtype=float)
        rot_i = np.asarray(rot_i, dtype=float)
        rot_j = np.asarray(rot_j, dtype=float)
        if length.shape[0] != xi.shape[0]:
            raise ValueError(f"{xi.shape[0]} rows but {length.shape[0]} elements selected")
        frame_t = np.swapaxes(mean_frames(rot_i, rot_j), 1, 2)
        dx = np.asarray(xj, dtype=float) - xi
        half_skew = np.zeros((xi.shape[0], 3, 3))
        half_skew[:, 0, 1], half_skew[:, 0, 2] = -0.5 * dx[:, 2], 0.5 * dx[:, 1]
        half_skew[:, 1, 0], half_skew[:, 1, 2] = 0.5 * dx[:, 2], -0.5 * dx[:, 0]
        half_skew[:, 2, 0], half_skew[:, 2, 1] = -0.5 * dx[:, 1], 0.5 * dx[:, 0]
        b = np.zeros((xi.shape[0], 6, 12))
        b[:, :3, 0:3] = -frame_t
        b[:, :3, 3:6] = frame_t @ half_skew @ rot_i
        b[:, :3, 6:9] = frame_t
        b[:, :3, 9:12] = frame_t @ half_skew @ rot_j
        b[:, 3:, 3:6] = -frame_t @ rot_i
        b[:, 3:, 9:12] = frame_t @ rot_j
        # batched matmul: a three-operand einsum was 7x slower
        return -(np.swapaxes(b, 1, 2) @ (d[:, :, None] * b)) / length[:, None, None]

    def dissipation(self, xi, xj, rot_i, rot_j, vi, vj, wi, wj, elements=slice(None)):
        """Dissipated power per element row, ``L (N . Gamma_dot + M . K_dot)`` [W], shape (m,).

        Parameters are those of :meth:`pair_loads`.
        """
        gamma_dot, kappa_dot, _, length, d = self.strain_rates(xi, xj, rot_i, rot_j, vi, vj,
                                                               wi, wj, elements)
        return length * (np.einsum("mi,mi->m", d[:, :3] * gamma_dot, gamma_dot)
                         + np.einsum("mi,mi->m", d[:, 3:] * kappa_dot, kappa_dot))

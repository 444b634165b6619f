"""Wall contact of the pipe body between the string nodes (one contact point per element).

Plain, vectorised numpy (no Exudyn).  The node contacts of :class:`exudrill.contact.WallContact`
touch the wall with the largest radius next to the node (the tool joint or stabiliser); between
two nodes the pipe body, of the smaller body radius, can touch the wall too: in a sharp dogleg
under tension (the pipe is pulled straight between its tool joints against the inner wall), at
a change of curvature, or where collars of one diameter lie along a curved hole.  This module
puts one more contact point at the middle of every element.

Where the mid-point is
----------------------
Exudyn's geometrically exact beam interpolates the centre line linearly between its nodes (a
chord), which says nothing about where the pipe between them is.  The mid-point position is
reconstructed from the two node positions ``x_i, x_j`` and pipe axes ``a_i, a_j`` (the first
axes of the node frames) with the deflection shape of a beam-column loaded only at its ends,

    x_m = (x_i + x_j) / 2 + h (a_i - a_j),       h = (L / 8) phi(u),                       (1)
    phi(u) = (4 / u) tanh(u / 4),                 u = L sqrt(T / EI)   (T > 0),

with ``L`` the element length and ``T`` its axial force.  Without tension (``phi = 1``) this
is the cubic Hermite interpolant of the end slopes (the Euler-Bernoulli shape, whose mid-point
lies on the circular arc through the nodes for a constant curvature); under tension the
homogeneous solution of ``EI w'''' - T w'' = 0`` with the same end slopes puts the symmetric
(bow) part of the shape at ``tanh(u/4)/u`` of ``L`` instead of ``1/4`` (Timoshenko & Gere 1961,
sec. 1.11, beam-column with end moments), so a taut pipe runs close to the chord between its
tool joints and its body can touch the inner wall of a dogleg.  Compression keeps ``phi = 1``:
the within-element bulge towards buckling is left to a finer mesh (a buckling wave needs
several elements anyway).  The axial force comes from the chord strain,
``T = EA (|x_j - x_i| / L - 1)`` (in the effective-tension form of the beam string, the
element strain carries the effective tension, the one that stiffens the pipe laterally).  The
sag of the span under its own weight (``q L^4 / 384 EI``, 4 mm for 5" drill pipe over 9.1 m
lying horizontally, against 19 mm of tool-joint-to-body clearance) is not included.

The mid-point moves with ``v_m = (v_i + v_j)/2 + h (w_i x a_i - w_j x a_j)`` and turns with
``w_m = (w_i + w_j) / 2`` (``h`` held for the rate); it touches the wall with the law of the
node contacts (penalty normal force, friction ellipse in the local axial and circumferential
directions, eqs. (1)-(3) of :mod:`exudrill.contact`) using the body radius, the element's
friction factors and a penalty stiffness ``k' L / 2`` (half the element's length; the node
contacts keep theirs).

Node loads
----------
A force ``F`` and moment ``M`` at the mid-point go to the nodes by the virtual work of (1)
with ``h`` frozen, ``delta x_m = (delta x_i + delta x_j)/2 + h (delta theta_i x a_i -
delta theta_j x a_j)``:

    F_i = F_j = F / 2,     M_i = M / 2 + h a_i x F,     M_j = M / 2 - h a_j x F.            (2)

Their resultant is exactly ``F`` and ``M + x_m x F`` about the origin, whatever ``h`` is.

References
----------
Timoshenko, S.P., Gere, J.M. (1961). Theory of Elastic Stability, 2nd ed. McGraw-Hill,
    sec. 1.11 (beam-columns with end moments).
Ho, H.-S. (1988). An improved modeling program for computing the torque and drag in
    directional and deep wells. SPE 18047 (tool-joint and pipe-body contact of a stiff
    string).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .contact import ContactState, PenaltyWall, WallContact, cross
from .errors import ConfigError, ModelError
from .string.geometry import StringGeometry

#: ``u`` below this uses the series ``phi = 1 - u^2/48`` (tanh(u/4)/u loses digits) [-].
_SMALL_U = 1.0e-3


@dataclass(frozen=True, eq=False)
class BodyContactResult:
    """Mid-span contacts of the elements at one evaluation (SI, global components).

    Attributes
    ----------
    state : ContactState
        Contact of the mid-points (one row per element, or per requested row).
    position : numpy.ndarray, shape (m, 3)
        Mid-point positions of eq. (1) [m].
    lever : numpy.ndarray, shape (m,)
        ``h`` of eq. (1) [m].
    load_i, load_j : numpy.ndarray, shape (m, 6)
        Global force [N] and moment [N m] on the element's first and second node, eq. (2).
    """

    state: ContactState
    position: np.ndarray
    lever: np.ndarray
    load_i: np.ndarray
    load_j: np.ndarray


def body_wall(geometry: StringGeometry, element_length=None, *,
              stiffness_per_length: float = 1.0e6, damping_ratio: float = 0.2,
              transition: float = 1.0e-4) -> PenaltyWall:
    """The penalty law of the mid-span contacts: ``k = k' L / 2``, ``c = 2 zeta sqrt(k m)``.

    Parameters
    ----------
    geometry : StringGeometry
    element_length : array_like, optional
        [m]; default the geometry's element lengths.
    stiffness_per_length : float
        ``k'`` [N/m per m of string] (as :func:`exudrill.contact.default_wall`).
    damping_ratio : float
        [-], with ``m`` half the element's mass.
    transition : float
        Smoothing penetration [m].
    """
    if not (np.isfinite(stiffness_per_length) and stiffness_per_length > 0.0):
        raise ConfigError(f"stiffness_per_length must be > 0 N/m^2, got {stiffness_per_length}",
                          key="contact.stiffness_per_length")
    if not (np.isfinite(damping_ratio) and damping_ratio >= 0.0):
        raise ConfigError(f"damping_ratio must be >= 0, got {damping_ratio}",
                          key="contact.damping_ratio")
    length = np.asarray(geometry.element_length if element_length is None else element_length,
                        dtype=float)
    k = 0.5 * stiffness_per_length * length
    mass = 0.5 * np.asarray(geometry.linear_mass, dtype=float) * length
    return PenaltyWall(stiffness=k, damping=2.0 * damping_ratio * np.sqrt(k * mass),
                       transition=transition)


def tension_shape_factor(tension, length, bending_stiffness) -> np.ndarray:
    """``phi(u)`` of eq. (1): the bow of a beam-column relative to the Hermite cubic [-].

    Parameters
    ----------
    tension : array_like
        Axial force [N] (compression gives 1).
    length : array_like
        [m].
    bending_stiffness : array_like
        ``EI`` [N m^2].
    """
    u = np.asarray(length, dtype=float) * np.sqrt(
        np.maximum(np.asarray(tension, dtype=float), 0.0) / np.asarray(bending_stiffness,
                                                                        dtype=float))
    safe = np.maximum(u, _SMALL_U)
    return np.where(u > _SMALL_U, 4.0 * np.tanh(0.25 * safe) / safe, 1.0 - u * u / 48.0)


class PipeBodyContact:
    """Wall contact of the pipe body at the middle of every element, eqs. (1)-(2).

    Parameters
    ----------
    geometry : StringGeometry
    nodes : WallContact
        The node contacts; the mid-points share their hole axis, friction law and friction
        switches (read at every evaluation, so switching them on the node contacts switches
        them here too).
    element_length : array_like, optional
        Unstressed element lengths [m] (the beams' lengths); default the geometry's.
    body_radius : array_like, optional
        Radius of the pipe body touching the wall per element [m]; default half the outer
        diameter.
    mu_axial, mu_rotational : array_like, optional
        Friction factors per element [-]; default the geometry's section factors.
    wall : PenaltyWall, optional
        Per-element normal law; default :func:`body_wall`.
    tension_shape : bool
        Use the beam-column shape of eq. (1) (True) or the plain Hermite cubic (``phi = 1``).
    """

    def __init__(self, geometry: StringGeometry, nodes: WallContact, *, element_length=None,
                 body_radius=None, mu_axial=None, mu_rotational=None,
                 wall: PenaltyWall | None = None, tension_shape: bool = True):
        if not isinstance(geometry, StringGeometry):
            raise ModelError("geometry must be a StringGeometry")
        ne = geometry.element_count
        self.element_count = ne
        self.nodes = nodes
        self.tension_shape = bool(tension_shape)
        length = np.asarray(geometry.element_length if element_length is None
                            else element_length, dtype=float)
        if length.shape != (ne,) or np.any(~(length > 0.0)):
            raise ConfigError(f"element_length must be {ne} positive lengths [m]",
                              key="element_length")
        self.element_length = length
        self.axial_stiffness = np.asarray(geometry.axial_stiffness, dtype=float)
        self.bending_stiffness = np.asarray(geometry.bending_stiffness, dtype=float)
        radius = (0.5 * np.asarray(geometry.outer_diameter, dtype=float) if body_radius is None
                  else body_radius)
        md = np.asarray(geometry.element_md, dtype=float)
        centre, tangent, _ = nodes.axis.point(md)
        self.points = WallContact.at_points(
            nodes.axis, md, centre, tangent, radius,
            geometry.friction_axial if mu_axial is None else mu_axial,
            geometry.friction_rotational if mu_rotational is None else mu_rotational,
            wall if wall is not None else body_wall(geometry, length),
            friction_law=nodes.friction_law, label="pipe body of element")

    @property
    def body_radius(self) -> np.ndarray:
        """Contact radius of the pipe body per element [m]."""
        return self.points.contact_radius

    def lever(self, xi, xj, elements=slice(None)) -> np.ndarray:
        """``h = L phi / 8`` of eq. (1) per row [m]."""
        length = _take(self.element_length, elements)
        if not self.tension_shape:
            return 0.125 * length
        chord = xj - xi
        strain = np.sqrt(np.einsum("ij,ij->i", chord, chord)) / length - 1.0
        tension = _take(self.axial_stiffness, elements) * strain
        return 0.125 * length * tension_shape_factor(tension, length,
                                                     _take(self.bending_stiffness, elements))

    def midpoints(self, xi, xj, ai, aj, elements=slice(None)):
        """Mid-point positions of eq. (1) [m] and the levers ``h`` [m]."""
        h = self.lever(xi, xj, elements)
        return 0.5 * (xi + xj) + h[:, None] * (ai - aj), h

    def evaluate_pairs(self, xi, xj, ai, aj, vi, vj, wi, wj, elements=slice(None), *,
                       friction: bool = True, prescribed_axial_velocity=None,
                       prescribed_rotation_rate=None) -> BodyContactResult:
        """Mid-span contact of element rows given their two nodes' states.

        Parameters
        ----------
        xi, xj : array_like, shape (m, 3)
            Positions of the element's first and second node [m].
        ai, aj : array_like, shape (m, 3)
            Their pipe axes (unit) [-].
        vi, vj, wi, wj : array_like, shape (m, 3)
            Their velocities [m/s] and angular velocities [rad/s], global components.
        elements : slice or array_like of int
            Element of each row (rows may repeat elements); default all elements in order.
        friction, prescribed_axial_velocity, prescribed_rotation_rate :
            As in :meth:`exudrill.contact.WallContact.evaluate`.

        Returns
        -------
        BodyContactResult
        """
        points = self.points
        nodes = self.nodes
        points.axial_friction_moment = nodes.axial_friction_moment
        points.lateral_friction = nodes.lateral_friction
        points.friction_torque = nodes.friction_torque
        points.friction_law = nodes.friction_law
        xm, h = self.midpoints(xi, xj, ai, aj, elements)
        vm = 0.5 * (vi + vj) + h[:, None] * (cross(wi, ai) - cross(wj, aj))
        wm = 0.5 * (wi + wj)
        state = points.evaluate(xm, vm, wm, friction=friction,
                                prescribed_axial_velocity=prescribed_axial_velocity,
                                prescribed_rotation_rate=prescribed_rotation_rate,
                                nodes=None if isinstance(elements, slice) else elements)
        load_i, load_j = self.node_loads(state.force, state.moment, ai, aj, h)
        return BodyContactResult(state=state, position=xm, lever=h, load_i=load_i,
                                 load_j=load_j)

    @staticmethod
    def node_loads(force, moment, ai, aj, h):
        """Eq. (2): a mid-point force and moment as loads on the two nodes (global, (m, 6))."""
        half_f = 0.5 * force
        half_m = 0.5 * moment
        arm = h[:, None] * force
        load_i = np.concatenate([half_f, half_m + cross(ai, arm)], axis=1)
        load_j = np.concatenate([half_f, half_m - cross(aj, arm)], axis=1)
        return load_i, load_j

    def evaluate(self, position, velocity, axes, angular_velocity, **kwargs):
        """Mid-span contacts of the whole string and their node loads.

        Parameters
        ----------
        position, velocity, axes, angular_velocity : array_like, shape (n+1, 3)
            Node positions [m], velocities [m/s], pipe axes [-] and angular velocities
            [rad/s], global.
        **kwargs
            ``friction`` and the prescribed slip of :meth:`evaluate_pairs`.

        Returns
        -------
        result : BodyContactResult
        loads : numpy.ndarray, shape (n+1, 6)
            Global forces and moments on the nodes.
        """
        x = np.asarray(position, dtype=float)
        v = np.asarray(velocity, dtype=float)
        a = np.asarray(axes, dtype=float)
        w = np.asarray(angular_velocity, dtype=float)
        if x.shape != (self.element_count + 1, 3):
            raise ModelError(f"expected {self.element_count + 1} nodes, got {x.shape[0]}")
        result = self.evaluate_pairs(x[:-1], x[1:], a[:-1], a[1:], v[:-1], v[1:], w[:-1],
                                     w[1:], **kwargs)
        return result, scatter_pairs(result.load_i, result.load_j)


def scatter_pairs(load_i, load_j) -> np.ndarray:
    """Sum per-element loads on (node e, node e+1) into per-node loads, shape (n+1, k)."""
    out = np.zeros((load_i.shape[0] + 1, load_i.shape[1]))
    out[:-1] += load_i
    out[1:] += load_j
    return out


def _take(values, rows):
    return values[rows] if isinstance(rows, slice) else np.take(values, rows)

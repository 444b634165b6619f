"""Borehole-wall contact of a 3-D drill string: geometry, penalty normal force, friction loads.

Plain, vectorised numpy (no Exudyn): the beam string model (:mod:`exudrill.string.beam`) calls
:meth:`WallContact.evaluate` once per force evaluation for *all* nodes at once.

Geometry
--------
The hole axis is the well path through the string's reference nodes, a cubic Hermite curve
through the node positions with the path tangents as end slopes (C1, and within ``~h^4 kappa^3``
of the minimum-curvature arcs); above the top and below the last node it continues straight
along the end tangents (:class:`BoreholeAxis`).  A node at ``x`` is projected on the axis at
the md ``s`` = its reference md plus its axial displacement (optionally refined by Newton's
method on ``(x - c(s)) . c'(s) = 0``), which keeps the contact right when the string slides
along the hole.  With ``c`` the axis point and ``t`` the axis tangent there, the radial offset
and the penetration into the wall are

    d = (x - c) - ((x - c) . t) t,      delta = |d| - (r_hole - r_contact)              (1)

``r_contact`` is the radius touching the wall at that node: the pipe body, a tool joint or a
stabiliser blade (half the largest ``contact_diameter`` of the adjacent elements).  The outward
contact normal is ``n = d / |d|`` and the circumferential direction ``b = t x n``.

Normal force (:class:`PenaltyWall`)
-----------------------------------
A unilateral Kelvin-Voigt penalty contact (spring ``k`` and dashpot ``c`` acting while the node
penetrates; the linear "spring-dashpot" continuous contact model of Gilardi & Sharf 2002,
sec. 3.1, as used for drill-string/borehole impacts by Christoforou & Yigit 2003, sec. 2 and
Khulief, Al-Sulaiman & Bashmal 2007, sec. 2.3).  Its onset is smoothed over a short
penetration ``s`` so that Newton's method sees a C1 force:

    f_k = k delta^2 / (2 s)          for 0 < delta < s,
    f_k = k (delta - s/2)            for delta >= s,                                     (2)
    N   = max(0, f_k + c min(delta/s, 1) d(delta)/dt),

with ``N = 0`` for ``delta <= 0``; the clip at zero removes the sticky pull of the dashpot while
the node leaves the wall (as in :class:`exudrill.bit.BottomContact`).  ``s = 0`` gives the
plain linear law.

Friction
--------
The contact point ``x + r_contact n`` moves with ``v_c = v + omega x (r_contact n)``; its
slip components ``v_a = v_c . t`` (axial, positive downhole) and ``v_t = v_c . b`` (positive in
the direction of positive rotation, ``v_t = omega_axial r_contact`` for pure rotation) go into
any friction law of :mod:`exudrill.friction` (default the friction ellipse, the law of the
lumped model).  The friction force ``f_a t + f_t b`` acts at the contact point, so the node
receives the force ``-N n + f_a t + f_t b`` and the moment

    M = (r_contact n) x (f_a t + f_t b) = r_contact (f_t t - f_a b).                      (3)

In statics there are no velocities: a *prescribed* slip (trip speed and rotary speed) sets the
friction direction, as in the soft-string model (EXUDYN_NOTES, "Statics").

References
----------
Gilardi, G., Sharf, I. (2002). Literature survey of contact dynamics modelling. Mech. Mach.
    Theory 37, 1213-1239.
Christoforou, A.P., Yigit, A.S. (2003). Fully coupled vibrations of actively controlled
    drillstrings. J. Sound Vib. 267, 1029-1045.
Khulief, Y.A., Al-Sulaiman, F.A., Bashmal, S. (2007). Vibration analysis of drillstrings with
    self-excited stick-slip oscillations. J. Sound Vib. 299, 540-558.
Dadfar, R. et al. (2019). Drilling Library: A Modelica library for the simulation of well
    construction. Proc. 13th Int. Modelica Conf., sec. 2.3.4 (friction ellipse).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import ConfigError, ModelError
from .friction import EllipticFriction, node_friction_factors
from .string.geometry import StringGeometry

#: Rotation angles below this use the series of the Rodrigues coefficients [rad].
_SMALL_ANGLE = 1.0e-4


# ------------------------------------------------------------------------------ rotations
def cross(a, b) -> np.ndarray:
    """Row-wise cross product of two (n, 3) arrays (faster than ``numpy.cross`` for small n)."""
    out = np.empty(np.broadcast_shapes(np.shape(a), np.shape(b)))
    out[..., 0] = a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1]
    out[..., 1] = a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2]
    out[..., 2] = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    return out


def _dot(a, b) -> np.ndarray:
    """Row-wise dot product of two (n, 3) arrays."""
    return np.einsum("ij,ij->i", a, b)


def rotation_matrices(rotation_vectors) -> np.ndarray:
    """Rotation matrices of rotation vectors (Rodrigues' formula), vectorised.

    ``R = I + a [v]x + b [v]x^2`` with ``a = sin(phi)/phi``, ``b = (1 - cos(phi))/phi^2``,
    ``phi = |v|`` (e.g. Bauchau 2011, Flexible Multibody Dynamics, eq. 13.64); series for
    small angles.

    Parameters
    ----------
    rotation_vectors : array_like, shape (n, 3)
        Rotation vectors [rad].

    Returns
    -------
    numpy.ndarray, shape (n, 3, 3)
        ``R`` maps body-frame to global components.
    """
    v = np.asarray(rotation_vectors, dtype=float).reshape(-1, 3)
    phi2 = np.einsum("ij,ij->i", v, v)
    phi = np.sqrt(phi2)
    small = phi < _SMALL_ANGLE
    safe = np.where(small, 1.0, phi)
    a = np.where(small, 1.0 - phi2 / 6.0, np.sin(safe) / safe)
    b = np.where(small, 0.5 - phi2 / 24.0, (1.0 - np.cos(safe)) / (safe * safe))
    x, y, z = v[:, 0], v[:, 1], v[:, 2]
    r = np.empty((v.shape[0], 3, 3))
    r[:, 0, 0] = 1.0 - b * (y * y + z * z)
    r[:, 1, 1] = 1.0 - b * (x * x + z * z)
    r[:, 2, 2] = 1.0 - b * (x * x + y * y)
    bxy, bxz, byz = b * x * y, b * x * z, b * y * z
    r[:, 0, 1] = bxy - a * z
    r[:, 1, 0] = bxy + a * z
    r[:, 0, 2] = bxz + a * y
    r[:, 2, 0] = bxz - a * y
    r[:, 1, 2] = byz - a * x
    r[:, 2, 1] = byz + a * x
    return r


def rotation_vectors(matrices) -> np.ndarray:
    """Rotation vectors (angle <= pi) of rotation matrices, the inverse of Rodrigues' formula.

    Parameters
    ----------
    matrices : array_like, shape (n, 3, 3)

    Returns
    -------
    numpy.ndarray, shape (n, 3)
        Rotation vectors [rad]; near ``pi`` the axis comes from the symmetric part.
    """
    r = np.asarray(matrices, dtype=float).reshape(-1, 3, 3)
    axial = 0.5 * np.stack([r[:, 2, 1] - r[:, 1, 2], r[:, 0, 2] - r[:, 2, 0],
                            r[:, 1, 0] - r[:, 0, 1]], axis=1)
    sin_phi = np.linalg.norm(axial, axis=1)
    cos_phi = 0.5 * (np.trace(r, axis1=1, axis2=2) - 1.0)
    phi = np.arctan2(sin_phi, np.clip(cos_phi, -1.0, 1.0))
    out = np.zeros_like(axial)
    regular = (sin_phi > 1e-6) | (cos_phi > 0.0)
    small = regular & (sin_phi <= 1e-6)
    big = regular & ~small
    out[small] = axial[small]
    out[big] = axial[big] * (phi[big] / sin_phi[big])[:, None]
    near_pi = ~regular
    if np.any(near_pi):
        sym = 0.5 * (r[near_pi] + np.eye(3)[None])
        column = np.argmax(np.einsum("kii->ki", sym), axis=1)
        axis = sym[np.arange(sym.shape[0]), :, column]
        axis /= np.linalg.norm(axis, axis=1)[:, None]
        out[near_pi] = axis * phi[near_pi][:, None]
    return out


def axis_angle(reference, rotation) -> np.ndarray:
    """Turn about the x axis of ``reference`` that ``rotation`` adds, in (-pi, pi] [rad].

    The angle of the x (axial) component of ``reference^T rotation`` (its twist part):
    for frames whose x axis is the pipe axis, how far a node has turned about it.
    ``reference`` and ``rotation`` are rotation matrices, shape (..., 3, 3), broadcast.
    """
    rel = np.einsum("...ji,...jk->...ik", reference, rotation)
    return np.arctan2(rel[..., 2, 1] - rel[..., 1, 2], rel[..., 1, 1] + rel[..., 2, 2])


def unwrap_near(angle, reference):
    """``angle`` shifted by whole turns to within pi of ``reference`` [rad]."""
    return reference + (angle - reference + np.pi) % (2.0 * np.pi) - np.pi


def wrap_rotation_vectors(rotation_vectors) -> np.ndarray:
    """The equivalent rotation vectors with angle in [0, pi].

    A rotation vector ``v`` with ``|v| > pi`` describes the same rotation as
    ``v phi / |v|`` with ``phi = |v| - 2 pi k`` in ``[-pi, pi)``.  The beam string
    re-parametrises its nodes with this after every step, because a continuously rotating
    node would otherwise approach the ``2 pi`` singularity of the rotation-vector
    parametrisation.

    Parameters
    ----------
    rotation_vectors : array_like, shape (n, 3)
        [rad].

    Returns
    -------
    numpy.ndarray, shape (n, 3)
    """
    v = np.array(rotation_vectors, dtype=float).reshape(-1, 3)
    norm = np.linalg.norm(v, axis=1)
    big = norm > np.pi
    if np.any(big):
        angle = np.remainder(norm[big] + np.pi, 2.0 * np.pi) - np.pi
        v[big] *= (angle / norm[big])[:, None]
    return v


def minimal_rotation(a, b) -> np.ndarray:
    """Rotation matrices taking unit vectors ``a`` to ``b`` about ``a x b`` (vectorised).

    Parameters
    ----------
    a, b : array_like, shape (n, 3)
        Unit vectors.

    Returns
    -------
    numpy.ndarray, shape (n, 3, 3)
        For ``a = -b`` the rotation is by pi about an axis perpendicular to ``a``.
    """
    a = np.asarray(a, dtype=float).reshape(-1, 3)
    b = np.asarray(b, dtype=float).reshape(-1, 3)
    axis = np.cross(a, b)
    sin_angle = np.linalg.norm(axis, axis=1)
    cos_angle = np.einsum("ij,ij->i", a, b)
    angle = np.arctan2(sin_angle, cos_angle)
    with np.errstate(invalid="ignore", divide="ignore"):
        unit = np.where(sin_angle[:, None] > 1e-14, axis / sin_angle[:, None], 0.0)
    opposite = (sin_angle <= 1e-14) & (cos_angle < 0.0)
    if np.any(opposite):
        unit[opposite] = perpendicular(a[opposite])
    return rotation_matrices(unit * angle[:, None])


def perpendicular(vectors) -> np.ndarray:
    """A unit vector perpendicular to each of ``vectors`` (shape (n, 3))."""
    v = np.asarray(vectors, dtype=float).reshape(-1, 3)
    helper = np.zeros_like(v)
    helper[np.arange(v.shape[0]), np.argmin(np.abs(v), axis=1)] = 1.0
    out = np.cross(v, helper)
    return out / np.linalg.norm(out, axis=1)[:, None]


def rotation_minimising_frames(tangents, first_normal=None) -> np.ndarray:
    """Frames along a polyline of tangents by parallel transport (no twist between nodes).

    Frame ``i`` has its x axis along ``tangents[i]``; frame ``i+1`` is frame ``i`` turned by the
    minimal rotation taking ``t_i`` to ``t_(i+1)`` (the discrete rotation-minimising frame of
    Wang, Jüttler, Zheng & Liu 2008, ACM TOG 27(1), "double reflection" limit).  The relative
    rotation of neighbouring frames then has no component along the tangent, so a beam built
    on these frames carries no torsion.

    Parameters
    ----------
    tangents : array_like, shape (n, 3)
        Unit tangents.
    first_normal : array_like, shape (3,), optional
        The first frame's y axis (projected normal to ``tangents[0]``); default: the direction
        of the largest-magnitude component not along the tangent.

    Returns
    -------
    numpy.ndarray, shape (n, 3, 3)
        Columns: tangent, normal, binormal.
    """
    t = np.asarray(tangents, dtype=float).reshape(-1, 3)
    t = t / np.linalg.norm(t, axis=1)[:, None]
    if first_normal is None:
        y = perpendicular(t[:1])[0]
    else:
        y = np.asarray(first_normal, dtype=float)
        y = y - np.dot(y, t[0]) * t[0]
        if np.linalg.norm(y) < 1e-12:
            raise ModelError("first_normal is parallel to the first tangent")
        y = y / np.linalg.norm(y)
    frames = np.empty((t.shape[0], 3, 3))
    frames[0] = np.column_stack([t[0], y, np.cross(t[0], y)])
    steps = minimal_rotation(t[:-1], t[1:])
    for i in range(1, t.shape[0]):
        frames[i] = steps[i - 1] @ frames[i - 1]
    return frames


# ------------------------------------------------------------------------------ hole axis
@dataclass(frozen=True, eq=False)
class BoreholeAxis:
    """The hole axis as a cubic Hermite curve through stations, with the hole radius.

    Parameters
    ----------
    md : numpy.ndarray, shape (m,)
        Strictly increasing measured depths of the stations [m].
    position : numpy.ndarray, shape (m, 3)
        Station positions (north, east, tvd) [m].
    tangent : numpy.ndarray, shape (m, 3)
        Unit tangents of the path at the stations (downhole) [-].
    hole_radius : numpy.ndarray, shape (m-1,)
        Hole radius in each interval (casing inner or open-hole radius) [m].
    """

    md: np.ndarray
    position: np.ndarray
    tangent: np.ndarray
    hole_radius: np.ndarray

    def __post_init__(self):
        md = np.asarray(self.md, dtype=float)
        if md.ndim != 1 or md.size < 2 or np.any(np.diff(md) <= 0.0):
            raise ModelError("the hole axis needs at least two stations with increasing md")
        if np.shape(self.position) != (md.size, 3) or np.shape(self.tangent) != (md.size, 3):
            raise ModelError("hole axis positions and tangents must have shape (stations, 3)")
        if np.shape(self.hole_radius) != (md.size - 1,) or np.any(
                np.asarray(self.hole_radius) <= 0.0):
            raise ModelError("the hole radius needs one positive value per axis interval")

    @classmethod
    def from_geometry(cls, geometry: StringGeometry) -> BoreholeAxis:
        """The axis through the string's nodes, with the hole diameters of its elements."""
        return cls(md=np.asarray(geometry.node_md, dtype=float).copy(),
                   position=np.asarray(geometry.node_position, dtype=float).copy(),
                   tangent=np.asarray(geometry.node_tangent, dtype=float).copy(),
                   hole_radius=0.5 * np.asarray(geometry.hole_diameter, dtype=float))

    def _interval(self, md):
        k = np.searchsorted(self.md, md, side="right") - 1
        # in-place bounds: np.clip's Python overhead is comparable to the search itself
        np.maximum(k, 0, out=k)
        np.minimum(k, self.md.size - 2, out=k)
        return k

    def _coefficients(self):
        """Per-interval table of the cubic and its slope, built once.

        Returns
        -------
        table : numpy.ndarray, shape (7, m-1, 3)
            0-3: power-basis coefficients of ``c(u) = a0 + a1 u + a2 u^2 + a3 u^3``,
            ``u = (s - md_k) / h_k`` [m]; 4-6: ``(a1, 2 a2, 3 a3) / h_k`` of the slope
            ``dc/ds`` [-].  One array, so that one gather along axis 1 fetches all
            coefficients, each then a contiguous (n, 3) block.
        start : numpy.ndarray, shape (m-1,)
            md of the interval starts [m].
        inverse_length : numpy.ndarray, shape (m-1,)
            ``1 / h_k`` [1/m].
        """
        cached = self.__dict__.get("_power_basis")
        if cached is None:
            h = np.diff(self.md)
            inv_h = 1.0 / h
            p0, p1 = self.position[:-1], self.position[1:]
            m0, m1 = self.tangent[:-1] * h[:, None], self.tangent[1:] * h[:, None]
            a2 = 3.0 * (p1 - p0) - 2.0 * m0 - m1
            a3 = 2.0 * (p0 - p1) + m0 + m1
            table = np.stack([p0, m0, a2, a3, m0 * inv_h[:, None], 2.0 * a2 * inv_h[:, None],
                              3.0 * a3 * inv_h[:, None]])
            cached = (table, np.ascontiguousarray(self.md[:-1]), inv_h)
            object.__setattr__(self, "_power_basis", cached)
        return cached

    def point(self, md):
        """Axis point, unit tangent and ``|dc/ds|`` at measured depths ``md``.

        Parameters
        ----------
        md : array_like, shape (n,)
            [m]; outside the stations the axis continues straight along the end tangents.

        Returns
        -------
        centre : numpy.ndarray, shape (n, 3)
            [m].
        tangent : numpy.ndarray, shape (n, 3)
            Unit tangent [-].
        speed : numpy.ndarray, shape (n,)
            ``|dc/ds|`` of the Hermite parametrisation (1 on straight extensions) [-].
        """
        s = np.asarray(md, dtype=float).reshape(-1)
        k = self._interval(s)
        table, start, inv_h = self._coefficients()
        c = np.take(table, k, axis=1)
        u = (s - start[k]) * inv_h[k]
        np.maximum(u, 0.0, out=u)
        np.minimum(u, 1.0, out=u)
        u = u[:, None]
        centre = c[0] + u * (c[1] + u * (c[2] + u * c[3]))
        slope = c[4] + u * (c[5] + u * c[6])
        speed = np.sqrt(np.einsum("ij,ij->i", slope, slope))
        tangent = slope / speed[:, None]
        outside = np.flatnonzero((s < self.md[0]) | (s > self.md[-1]))
        if outside.size:
            # only the few rows beyond the ends (top node, bit) take the straight extension
            end = np.where(s[outside] < self.md[0], 0, self.md.size - 1)
            centre[outside] = (self.position[end]
                               + (s[outside] - self.md[end])[:, None] * self.tangent[end])
            tangent[outside] = self.tangent[end]
            speed[outside] = 1.0
        return centre, tangent, speed

    def locate(self, points, md_guess, iterations: int = 0):
        """Project points on the axis (nearest axis point near ``md_guess``).

        Parameters
        ----------
        points : array_like, shape (n, 3)
            [m].
        md_guess : array_like, shape (n,)
            Start values [m], e.g. reference md plus axial motion.
        iterations : int
            Newton steps ``s <- s + (x - c(s)) . t(s) / |c'(s)|`` on the curve (the curvature
            term is dropped: the hole's radius of curvature is far larger than the offsets).
            With 0 the axis point is taken on the tangent line at ``md_guess``: exact for
            straight holes and with an error ``kappa ds^2 / 2`` for a guess ``ds`` away (a
            guess from the axial displacement is off by far less than a millimetre).

        Returns
        -------
        md, centre, tangent : numpy.ndarray
            Projected md (n,) [m], axis point (n, 3) [m] and unit tangent (n, 3).
        """
        x = np.asarray(points, dtype=float).reshape(-1, 3)
        s = np.asarray(md_guess, dtype=float).reshape(-1).copy()
        centre, tangent, speed = self.point(s)
        for _ in range(iterations):
            s += np.einsum("ij,ij->i", x - centre, tangent) / speed
            centre, tangent, speed = self.point(s)
        shift = np.einsum("ij,ij->i", x - centre, tangent)
        return s + shift / speed, centre + shift[:, None] * tangent, tangent

    def radius_at(self, md) -> np.ndarray:
        """Hole radius at measured depths ``md`` (end values outside the stations) [m]."""
        return self.hole_radius[self._interval(np.asarray(md, dtype=float).reshape(-1))]


def radial_offset(points, centre, tangent):
    """Offset of points from the axis, normal to the axis tangent, eq. (1).

    Parameters
    ----------
    points, centre, tangent : array_like, shape (n, 3)
        Points [m], their axis points [m] and the unit axis tangents [-].

    Returns
    -------
    offset : numpy.ndarray, shape (n, 3)
        Radial offset vector ``d`` [m].
    distance : numpy.ndarray, shape (n,)
        ``|d|`` [m].
    """
    rel = np.asarray(points, dtype=float) - np.asarray(centre, dtype=float)
    t = np.asarray(tangent, dtype=float)
    offset = rel - np.einsum("ij,ij->i", rel, t)[:, None] * t
    return offset, np.linalg.norm(offset, axis=1)


def contact_frame(offset, distance, tangent):
    """Outward normal ``n = d/|d|`` and circumferential direction ``b = t x n``.

    Nodes on the axis (``|d| < 1e-12 m``, no contact possible with a positive clearance) get
    zero vectors.

    Returns
    -------
    normal, circumferential : numpy.ndarray, shape (n, 3)
    """
    t = np.asarray(tangent, dtype=float)
    d = np.asarray(distance, dtype=float)
    normal = np.asarray(offset, dtype=float) / np.maximum(d, 1e-12)[:, None]
    return normal, cross(t, normal)


def high_side_angle(offset, tangent, vertical=(0.0, 0.0, 1.0)):
    """Angle of the radial offset around the hole, measured from the low side [rad].

    0 is the low side (towards gravity), ``+-pi`` the high side; the sign follows the right-hand
    rule about the downhole tangent.  In a vertical hole the reference is north.

    Parameters
    ----------
    offset, tangent : array_like, shape (n, 3)
    vertical : array_like, shape (3,)
        The downward direction (north-east-down frame: +z).

    Returns
    -------
    numpy.ndarray, shape (n,)
    """
    t = np.asarray(tangent, dtype=float)
    g = np.asarray(vertical, dtype=float)[None, :] - np.einsum(
        "ij,j->i", t, np.asarray(vertical, dtype=float))[:, None] * t
    norm = np.linalg.norm(g, axis=1)
    vertical_hole = norm < 1e-9
    if np.any(vertical_hole):
        north = np.array([1.0, 0.0, 0.0])
        g[vertical_hole] = north - np.einsum("ij,j->i", t[vertical_hole], north)[:, None] * t[
            vertical_hole]
        norm[vertical_hole] = np.linalg.norm(g[vertical_hole], axis=1)
    low = g / norm[:, None]
    side = np.cross(t, low)
    d = np.asarray(offset, dtype=float)
    return np.arctan2(np.einsum("ij,ij->i", d, side), np.einsum("ij,ij->i", d, low))


# ------------------------------------------------------------------------------ normal law
@dataclass(frozen=True)
class PenaltyWall:
    """Unilateral, smoothed Kelvin-Voigt wall contact, eq. (2).

    Parameters
    ----------
    stiffness : float or array_like
        Penalty stiffness ``k`` per contact node [N/m].
    damping : float or array_like
        Dashpot ``c`` per contact node [N s/m].
    transition : float
        Smoothing penetration ``s`` [m] (0: plain linear law).
    """

    stiffness: object = 1.0e7
    damping: object = 0.0
    transition: float = 1.0e-4

    def __post_init__(self):
        k = np.asarray(self.stiffness, dtype=float)
        c = np.asarray(self.damping, dtype=float)
        if np.any(~np.isfinite(k)) or np.any(k <= 0.0):
            raise ConfigError(f"wall contact stiffness must be > 0 N/m, got {self.stiffness}",
                              key="contact.stiffness")
        if np.any(~np.isfinite(c)) or np.any(c < 0.0):
            raise ConfigError(f"wall contact damping must be >= 0 N s/m, got {self.damping}",
                              key="contact.damping")
        if not (np.isfinite(self.transition) and self.transition >= 0.0):
            raise ConfigError(f"contact transition must be >= 0 m, got {self.transition}",
                              key="contact.transition")

    def force(self, penetration, rate, index=None):
        """Normal force and its derivatives.

        Parameters
        ----------
        penetration : array_like
            ``delta`` [m], positive into the wall.
        rate : array_like
            ``d(delta)/dt`` [m/s].
        index : array_like of int, optional
            Entries of per-node ``stiffness`` / ``damping`` arrays to use for each value.

        Returns
        -------
        normal : numpy.ndarray
            ``N >= 0`` [N].
        d_penetration, d_rate : numpy.ndarray
            ``dN/d(delta)`` [N/m] and ``dN/d(rate)`` [N s/m].
        """
        delta = np.asarray(penetration, dtype=float)
        rate = np.asarray(rate, dtype=float)
        k, c = self._coefficients(index)
        s = self.transition
        inside = delta > 0.0
        if s > 0.0:
            ramp = np.clip(delta / s, 0.0, 1.0)
            elastic = np.where(delta < s, 0.5 * k * np.maximum(delta, 0.0) ** 2 / s,
                               k * (delta - 0.5 * s))
            d_elastic = k * ramp
            d_ramp = np.where(inside & (delta < s), 1.0 / s, 0.0)
        else:
            ramp = inside.astype(float)
            elastic = k * np.maximum(delta, 0.0)
            d_elastic = k * ramp
            d_ramp = np.zeros_like(delta)
        raw = elastic + c * ramp * rate
        active = inside & (raw > 0.0)
        normal = np.where(active, raw, 0.0)
        d_pen = np.where(active, d_elastic + c * d_ramp * rate, 0.0)
        d_rate = np.where(active, c * ramp, 0.0)
        return normal, d_pen, d_rate

    def _coefficients(self, index=None):
        """Stiffness and damping for each value (``index`` selects per-node entries)."""
        k = np.asarray(self.stiffness, dtype=float)
        c = np.asarray(self.damping, dtype=float)
        if index is not None and not isinstance(index, slice):
            k = np.take(k, index) if k.ndim else k
            c = np.take(c, index) if c.ndim else c
        return k, c

    def normal_force(self, penetration, rate, index=None) -> np.ndarray:
        """``N`` of eq. (2) alone [N] (the force function's path; :meth:`force` also gives the
        derivatives).

        With ``p = max(delta, 0)`` and ``a = min(p/s, 1)``, ``f_k = k (p a - s a^2 / 2)`` is
        ``k delta^2 / 2s`` below ``s`` and ``k (delta - s/2)`` above, and ``N = max(0, f_k +
        c a rate)`` is zero off the wall, so no branch masks are needed.
        """
        k, c = self._coefficients(index)
        s = self.transition
        p = np.maximum(np.asarray(penetration, dtype=float), 0.0)
        if s > 0.0:
            a = np.minimum(p * (1.0 / s), 1.0)
            raw = k * (p * a - (0.5 * s) * (a * a))
        else:
            a = (p > 0.0).astype(float)
            raw = k * p
        raw += c * a * np.asarray(rate, dtype=float)
        return np.maximum(raw, 0.0, out=raw)


# ------------------------------------------------------------------------------ all nodes
@dataclass(frozen=True)
class ContactState:
    """Wall contact of every node at one evaluation (SI, global components).

    Attributes
    ----------
    md : numpy.ndarray, shape (n,)
        md of the node's axis point [m].
    offset : numpy.ndarray, shape (n, 3)
        Radial offset from the hole axis [m].
    distance, penetration : numpy.ndarray, shape (n,)
        ``|d|`` and ``delta`` [m].
    normal_force : numpy.ndarray, shape (n,)
        ``N`` [N].
    friction_axial, friction_tangential : numpy.ndarray, shape (n,)
        Friction force components [N] (axial positive downhole).
    force, moment : numpy.ndarray, shape (n, 3)
        Total wall force [N] and moment about the node [N m] on the string.
    normal, tangent : numpy.ndarray, shape (n, 3)
        Contact normal and axis tangent.
    """

    md: np.ndarray
    offset: np.ndarray
    distance: np.ndarray
    penetration: np.ndarray
    normal_force: np.ndarray
    friction_axial: np.ndarray
    friction_tangential: np.ndarray
    force: np.ndarray
    moment: np.ndarray
    normal: np.ndarray
    tangent: np.ndarray

    @property
    def in_contact(self) -> np.ndarray:
        """True where the node presses on the wall."""
        return self.normal_force > 0.0


class WallContact:
    """Wall contact and friction of all string nodes, evaluated in one vectorised call.

    Parameters
    ----------
    geometry : StringGeometry
        The string (reference node md and positions, element contact and hole diameters,
        friction factors).
    wall : PenaltyWall, optional
        Normal law; default :meth:`default_wall` for this geometry.
    friction_law : object, optional
        A law of :mod:`exudrill.friction` (``forces(normal, v_axial, v_tangential, mu_axial,
        mu_rotational)``); default :class:`~exudrill.friction.EllipticFriction`.
        ``friction=False`` in :meth:`evaluate` switches friction off.
    mu_axial, mu_rotational : array_like, optional
        Friction factors per node [-]; default the geometry's section factors lumped to nodes.
    contact_radius : array_like, optional
        Radius touching the wall per node [m]; default half the largest contact diameter of
        the adjacent elements (tool joints, stabilisers).
    axis : BoreholeAxis, optional
        Hole axis; default through the geometry's nodes.
    lateral_friction : bool
        Apply the circumferential friction force ``f_t b`` on the node (it makes a rotating
        pipe climb the wall); when False only its moment about the axis, ``r_contact f_t``,
        acts (the soft-string convention).
    friction_torque : bool
        Apply the moment ``r_contact f_t t`` of the circumferential friction about the pipe
        axis (the friction torque).  The static stiff-string solve integrates it along the
        string instead (torsion decoupled, see :mod:`exudrill.stiff_string`).
    axial_friction_moment : bool
        Apply the moment ``-r_contact f_a b`` of the axial friction about the pipe axis
        (eq. 3).  The static stiff-string solve leaves it out (as soft-string models do): with
        point contacts its sensitivity ``r mu k`` to the penetration is of the order of the
        elements' rotational stiffness and, being non-symmetric, makes Newton's iteration
        cycle; in dynamics inertia and damping keep it benign.
    """

    def __init__(self, geometry: StringGeometry, *, wall: PenaltyWall | None = None,
                 friction_law=None, mu_axial=None, mu_rotational=None, contact_radius=None,
                 axis: BoreholeAxis | None = None, axial_friction_moment: bool = True,
                 lateral_friction: bool = True, friction_torque: bool = True):
        if not isinstance(geometry, StringGeometry):
            raise ModelError("geometry must be a StringGeometry")
        nn = geometry.node_count
        self._configure(
            axis=axis if axis is not None else BoreholeAxis.from_geometry(geometry),
            md=geometry.node_md, position=geometry.node_position,
            tangent=geometry.node_tangent,
            contact_radius=(node_contact_radius(geometry) if contact_radius is None else
                            _per_node(contact_radius, nn, "contact_radius")),
            mu_axial=(node_friction_factors(geometry.friction_axial, geometry.element_length)
                      if mu_axial is None else _per_node(mu_axial, nn, "mu_axial")),
            mu_rotational=(node_friction_factors(geometry.friction_rotational,
                                                 geometry.element_length)
                           if mu_rotational is None
                           else _per_node(mu_rotational, nn, "mu_rotational")),
            wall=wall if wall is not None else default_wall(geometry),
            friction_law=friction_law, axial_friction_moment=axial_friction_moment,
            lateral_friction=lateral_friction, friction_torque=friction_torque, label="node")

    @classmethod
    def at_points(cls, axis: BoreholeAxis, md, position, tangent, contact_radius, mu_axial,
                  mu_rotational, wall: PenaltyWall, *, friction_law=None,
                  axial_friction_moment: bool = True, lateral_friction: bool = True,
                  friction_torque: bool = True, label: str = "contact point") -> WallContact:
        """Contact of arbitrary string points (not the nodes), e.g. the pipe body between them.

        Parameters
        ----------
        axis : BoreholeAxis
        md, position, tangent : array_like, shapes (m,), (m, 3), (m, 3)
            Reference md [m], position on the axis [m] and axis tangent of each point.
        contact_radius, mu_axial, mu_rotational : array_like, shape (m,) or scalar
            [m], [-], [-].
        wall : PenaltyWall
            With per-point stiffness and damping (or scalars).
        label : str
            What the points are, for error messages.
        Other parameters as in the constructor.
        """
        md = np.asarray(md, dtype=float).reshape(-1)
        count = md.size
        self = cls.__new__(cls)
        self._configure(axis=axis, md=md, position=position, tangent=tangent,
                        contact_radius=_per_node(contact_radius, count, "contact_radius"),
                        mu_axial=_per_node(mu_axial, count, "mu_axial"),
                        mu_rotational=_per_node(mu_rotational, count, "mu_rotational"),
                        wall=wall, friction_law=friction_law,
                        axial_friction_moment=axial_friction_moment,
                        lateral_friction=lateral_friction, friction_torque=friction_torque,
                        label=label)
        return self

    def _configure(self, *, axis, md, position, tangent, contact_radius, mu_axial,
                   mu_rotational, wall, friction_law, axial_friction_moment, lateral_friction,
                   friction_torque, label):
        self.reference_md = np.asarray(md, dtype=float).reshape(-1).copy()
        nn = self.reference_md.size
        self.node_count = nn
        self.axial_friction_moment = bool(axial_friction_moment)
        self.lateral_friction = bool(lateral_friction)
        self.friction_torque = bool(friction_torque)
        self.axis = axis
        self.reference_position = np.asarray(position, dtype=float).reshape(nn, 3).copy()
        self.reference_tangent = np.asarray(tangent, dtype=float).reshape(nn, 3).copy()
        self.contact_radius = np.asarray(contact_radius, dtype=float)
        self.mu_axial = np.asarray(mu_axial, dtype=float)
        self.mu_rotational = np.asarray(mu_rotational, dtype=float)
        if np.any(self.contact_radius <= 0.0):
            raise ConfigError("contact radii must be > 0 m", key="contact_radius")
        if np.any(self.mu_axial < 0.0) or np.any(self.mu_rotational < 0.0):
            raise ConfigError("friction factors must be >= 0", key="friction")
        self.wall = wall
        self.friction_law = friction_law if friction_law is not None else EllipticFriction()
        clearance = self.clearance(self.reference_md)
        if np.any(clearance < 0.0):
            worst = int(np.argmin(clearance))
            raise ModelError(
                f"{label} {worst} (md {self.reference_md[worst]:.2f} m) does not fit into the "
                f"hole: contact radius {self.contact_radius[worst]:.4f} m exceeds the hole "
                f"radius {self.axis.radius_at(self.reference_md[worst:worst + 1])[0]:.4f} m")

    def _node_parameters(self, nodes):
        """Reference md, position, tangent, contact radius and friction factors per row.

        ``nodes`` is a slice (all nodes) or an index array; ``np.take`` gathers rows several
        times faster than fancy indexing of 2-D arrays (the Jacobian evaluates 6 rows per node).
        """
        if isinstance(nodes, slice):
            return (self.reference_md, self.reference_position, self.reference_tangent,
                    self.contact_radius, self.mu_axial, self.mu_rotational)
        return (np.take(self.reference_md, nodes), np.take(self.reference_position, nodes, axis=0),
                np.take(self.reference_tangent, nodes, axis=0), np.take(self.contact_radius, nodes),
                np.take(self.mu_axial, nodes), np.take(self.mu_rotational, nodes))

    def clearance(self, md) -> np.ndarray:
        """Radial clearance ``r_hole(md) - r_contact`` of each node at the axis md [m]."""
        return self.axis.radius_at(md) - self.contact_radius

    def evaluate(self, position, velocity, angular_velocity, *, friction: bool = True,
                 prescribed_axial_velocity=None, prescribed_rotation_rate=None,
                 md_guess=None, nodes=None) -> ContactState:
        """Wall forces and moments on all nodes, eqs. (1)-(3).

        Parameters
        ----------
        position, velocity : array_like, shape (n, 3)
            Node positions [m] and velocities [m/s] (global).
        angular_velocity : array_like, shape (n, 3)
            Node angular velocities, global components [rad/s].
        friction : bool
            Include wall friction.
        prescribed_axial_velocity, prescribed_rotation_rate : float or array_like, optional
            Slip used for the friction direction instead of the node motion (statics):
            trip speed along the axis [m/s] (positive downhole, i.e. running in) and rotary
            speed [rad/s] (positive clockwise from above).  Either given replaces the whole
            slip; the other counts as zero.
        md_guess : array_like, optional
            Start md of the projection on the axis; default reference md plus axial motion.
        nodes : array_like of int, optional
            String node of each row (default rows = nodes 0..n); rows may repeat nodes.

        Returns
        -------
        ContactState
        """
        x = np.asarray(position, dtype=float).reshape(-1, 3)
        v = np.asarray(velocity, dtype=float).reshape(-1, 3)
        w = np.asarray(angular_velocity, dtype=float).reshape(-1, 3)
        if nodes is None:
            if x.shape[0] != self.node_count:
                raise ModelError(f"expected {self.node_count} nodes, got {x.shape[0]}")
            nodes = slice(None)
        ref_md, ref_x, ref_t, r, mu_a, mu_r = self._node_parameters(nodes)
        if md_guess is None:
            md_guess = ref_md + _dot(x - ref_x, ref_t)
        # BoreholeAxis.locate with iterations=0, inlined: the axis point c(s) on the tangent
        # line at the guess, so x - centre is already normal to the tangent
        s_guess = np.asarray(md_guess, dtype=float).reshape(-1)
        c, tangent, speed = self.axis.point(s_guess)
        offset = x - c
        shift = _dot(offset, tangent)
        offset -= shift[:, None] * tangent
        md = s_guess + shift / speed
        distance = np.sqrt(_dot(offset, offset))
        normal, circumferential = contact_frame(offset, distance, tangent)
        penetration = distance - (self.axis.radius_at(md) - r)
        rate = _dot(v, normal)
        if hasattr(self.wall, "normal_force"):
            n_force = self.wall.normal_force(penetration, rate, index=nodes)
        else:  # a user wall law with only force()
            n_force = np.asarray(self.wall.force(penetration, rate, index=nodes)[0], float)
        force = n_force[:, None] * normal
        np.negative(force, out=force)
        rows = x.shape[0]
        moment = np.zeros((rows, 3))
        f_a = np.zeros(rows)
        f_t = np.zeros(rows)
        if friction:
            if prescribed_axial_velocity is not None or prescribed_rotation_rate is not None:
                v_a = np.broadcast_to(np.asarray(0.0 if prescribed_axial_velocity is None
                                                 else prescribed_axial_velocity, float),
                                      (rows,))
                v_t = r * np.broadcast_to(np.asarray(0.0 if prescribed_rotation_rate is None
                                                     else prescribed_rotation_rate, float),
                                          (rows,))
            else:
                # slip of the contact point v + w x (r n), projected without the cross product:
                # (w x n).t = -w.b and (w x n).b = w.t for the orthonormal frame (t, n, b)
                v_a = _dot(v, tangent) - r * _dot(w, circumferential)
                v_t = _dot(v, circumferential) + r * _dot(w, tangent)
            f_a, f_t = self.friction_law.forces(n_force, v_a, v_t, mu_a, mu_r)
            f_a = np.asarray(f_a, dtype=float)
            f_t = np.asarray(f_t, dtype=float)
            force += f_a[:, None] * tangent
            if self.lateral_friction:
                force += f_t[:, None] * circumferential
            if self.friction_torque:
                moment += (r * f_t)[:, None] * tangent
            if self.axial_friction_moment:
                moment -= (r * f_a)[:, None] * circumferential
        return ContactState(md=md, offset=offset, distance=distance, penetration=penetration,
                            normal_force=n_force, friction_axial=f_a, friction_tangential=f_t,
                            force=force, moment=moment, normal=normal, tangent=tangent)


def _per_node(value, count, key):
    try:
        return np.broadcast_to(np.asarray(value, dtype=float), (count,)).copy()
    except ValueError:
        raise ConfigError(f"expected a number or {count} values, got shape "
                          f"{np.shape(value)}", key=key) from None


def node_contact_radius(geometry: StringGeometry) -> np.ndarray:
    """Half the largest contact diameter of the elements next to each node [m]."""
    radius = 0.5 * np.asarray(geometry.contact_diameter, dtype=float)
    return np.maximum(np.concatenate([radius[:1], radius]), np.concatenate([radius, radius[-1:]]))


def tributary_length(element_length) -> np.ndarray:
    """Half of each adjacent element, per node [m]."""
    h = np.asarray(element_length, dtype=float)
    out = np.zeros(h.size + 1)
    out[:-1] += 0.5 * h
    out[1:] += 0.5 * h
    return out


def default_wall(geometry: StringGeometry, *, stiffness_per_length: float = 1.0e6,
                 damping_ratio: float = 0.2, transition: float = 1.0e-4) -> PenaltyWall:
    """A wall law scaled to the string: stiffness per length of string, damping per node mass.

    Parameters
    ----------
    geometry : StringGeometry
    stiffness_per_length : float
        ``k' `` [N/m per m of string]; node stiffness ``k = k' l`` with ``l`` the tributary
        length.  The default 1e6 N/m^2 lets a 5" pipe lying horizontally sink ~0.3 mm into
        the wall.
    damping_ratio : float
        ``c = 2 zeta sqrt(k m)`` with ``m`` the node's tributary mass [-].
    transition : float
        Smoothing penetration [m].
    """
    if not stiffness_per_length > 0.0:
        raise ConfigError(f"stiffness_per_length must be > 0, got {stiffness_per_length}",
                          key="contact.stiffness_per_length")
    if not damping_ratio >= 0.0:
        raise ConfigError(f"damping_ratio must be >= 0, got {damping_ratio}",
                          key="contact.damping_ratio")
    length = tributary_length(geometry.element_length)
    element_mass = np.asarray(geometry.linear_mass * geometry.element_length, dtype=float)
    mass = np.zeros(element_mass.size + 1)
    mass[:-1] += 0.5 * element_mass
    mass[1:] += 0.5 * element_mass
    k = stiffness_per_length * length
    return PenaltyWall(stiffness=k, damping=2.0 * damping_ratio * np.sqrt(k * mass),
                       transition=transition)

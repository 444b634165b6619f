"""The 3-D beam drill string on Exudyn: geometrically exact beams with borehole-wall contact.

Model
-----
Each element of :class:`~exudrill.string.geometry.StringGeometry` becomes one Exudyn
``ObjectBeamGeometricallyExact`` (shear-deformable, geometrically exact Simo-Reissner beam;
Simo 1985; Simo & Vu-Quoc 1986; in Exudyn: Gerstmayr 2023) between two ``NodeRigidBodyRotVecLG``
nodes (3 positions + 3 rotation-vector coordinates, Lie-group time integration; Holzinger &
Gerstmayr 2021).  The section (``exu.BeamSection``) is

    C = diag(EA, k G A, k G A, GJ, EI, EI),     inertia rho * diag(J, I, I),

with the element's effective ``EA`` and ``GJ`` (tool joints in series), the body ``EI``, the
steel area ``A = EA/E``, ``I = rho J / (2 rho)`` from the geometry's rotary inertia, and the
shear coefficient of a hollow circle (Cowper 1966, Table 1):

    k = 6 (1 + nu)(1 + m^2)^2 / [(7 + 6 nu)(1 + m^2)^2 + (20 + 12 nu) m^2],  m = ID/OD.   (1)

Section damping is stiffness proportional, ``D = beta C`` per strain component, with
``beta = 2 zeta / omega`` from modal ratios (:class:`BeamDamping`).  exudyn 1.13.6's
``ObjectBeamGeometricallyExact`` ignores the section's damping matrix (measured: a 2 % axial
ratio left the first axial mode undamped over 9 periods), so with ``section_damping=True`` it
is applied as strain-rate loads of our own (:mod:`exudrill.string.section_damping`).  Always
acting: the fluid drag per length (lateral, axial, torsional; mass proportional, in the force
function) and generalized-alpha's numerical damping (rho_inf < 1).

**Bending from the well curvature.**  Exudyn measures strains from the *reference*
configuration, so a string whose reference is built along the curved well carries no moment
there.  Here the reference is a straight, unstressed line along the global x axis (nodes at the
cumulative md of the elements, reference rotations zero), and the *initial*
configuration puts every node on the well path, its frame the discrete rotation-minimising
frame of the path tangents (:func:`exudrill.contact.rotation_minimising_frames`: no twist).
The string is therefore initially bent to the well curvature, with the moment ``EI kappa``
(Timoshenko & Gere: ``M = EI / rho_c``), and the wall must hold it there.
``reference="curved"`` builds the stress-free curved reference instead (for comparison).  The beam
lengths are the md lengths of the elements: Exudyn's element measures its axial strain along
the arc between its nodes (measured: chord lengths would stretch each element by
``kappa^2 L^2 / 24``, e.g. 25 kN of spurious tension in a 5 deg/30 m build with 10 m elements).

Loads and boundary conditions, all in **one** zero-mass ``ObjectGenericODE2`` over all beam
nodes with a vectorised force function (EXUDYN_NOTES "3-D beam string"):

* gravity and buoyancy per node, ``w = g (m' + rho_i A_i - rho_o A_o)`` times the tributary
  length (the effective-tension form of :mod:`exudrill.string.lumped`: the beam's axial force
  is the effective tension); densities per node in a :class:`~exudrill.string.lumped.FluidField`
  that a coupler may overwrite;
* wall contact and friction at every node (:class:`exudrill.contact.WallContact`: penalty
  normal force with damping, the friction ellipse of :mod:`exudrill.friction`);
* the top: node 0 is held laterally and in direction by an Exudyn ``GenericJoint`` (the top
  drive's quill); axially by the drill line spring of :class:`exudrill.surface.Drawworks`
  (``top_axial="block"``), a constraint (``"fixed"``, whose reaction is the hook load) or
  nothing; in rotation by the PI speed controller of :class:`exudrill.surface.TopDrive`
  (``top_rotation="speed"``: ``tau = K_p (Omega_sp - omega) + K_i (theta_sp - theta - w)``,
  limited to the drive's torque rating, ``w`` the windup the run's anti-windup removes), a
  prescribed torque, a constraint
  (``"fixed"``: the reaction is the surface torque) or nothing;
* the bit: :class:`exudrill.bit.BottomContact` with the hole bottom and a bit law of
  :mod:`exudrill.bit` for the torque (``hole_depth``), or a prescribed axial force and torque
  (``bit_force``, ``bit_torque``, for statics and buckling);
* mass imbalances (:class:`Imbalance`): the centrifugal force ``-m omega x (omega x r)`` of an
  eccentric mass ``m`` at ``r`` in the node frame;
* lateral, axial and torsional fluid damping per length.

These terms depend only on their own node, so their Jacobian is block diagonal (6 x 6 per
node); the optional pipe-body contact between the nodes (:mod:`exudrill.body_contact`) and
the section damping couple the two nodes of an element and add 12 x 12 element blocks
(:meth:`BeamStringModel._coupled_jacobian_blocks`).  Both are computed by forward differences
for all nodes (elements) at once: Exudyn needs only the combination
``f_q df/dq + f_qt df/dqt``, so the 6 states of every node perturbed along ``(f_q e_k, f_qt e_k)``
are stacked into one evaluation of the force function (6 N rows; the unperturbed forces are
those of the residual just evaluated at the same state), instead of 12 N evaluations
(EXUDYN_NOTES).

Statics: :func:`solve_static` (pseudo-transient continuation with generalized-alpha; Exudyn's
``SolveStatic`` does not converge once node rotations exceed ~1.5 rad, measured).

Solver notes (measured with exudyn 1.13.6, see docs/beam_string.md): the generalized-alpha
spectral radius must be <= ~0.6 for a rotating beam string (0.9 lets a spinning beam blow up
within 1-3 s at 5-10 ms steps); the rotation vectors of a rotating node approach the ``2 pi``
singularity, so they are re-parametrised to ``|theta| <= pi`` after every step
(:func:`exudrill.contact.wrap_rotation_vectors`); without the user Jacobian Exudyn
differentiates the force function numerically, one coordinate at a time (12 N calls).

References
----------
Simo, J.C. (1985). A finite strain beam formulation. The three-dimensional dynamic problem.
    Part I. Comput. Methods Appl. Mech. Eng. 49, 55-70.
Simo, J.C., Vu-Quoc, L. (1986). A three-dimensional finite-strain rod model. Part II.
    Comput. Methods Appl. Mech. Eng. 58, 79-116.
Gerstmayr, J. (2023). Exudyn - a C++-based Python package for flexible multibody systems.
    Multibody Syst. Dyn. 60, 533-561.
Holzinger, S., Gerstmayr, J. (2021). Time integration of rigid bodies modelled with three
    rotation parameters. Multibody Syst. Dyn. 53, 345-378.
Cowper, G.R. (1966). The shear coefficient in Timoshenko's beam theory. J. Appl. Mech. 33,
    335-340.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import exudyn as exu
import numpy as np
import scipy.sparse as sp
from exudyn.itemInterface import (
    GenericJoint,
    MarkerBodyRigid,
    MarkerNodeRigid,
    NodeRigidBodyRotVecLG,
    ObjectBeamGeometricallyExact,
    ObjectGenericODE2,
    ObjectGround,
)

from ..bit import BottomContact, DepthOfCutLaw
from ..body_contact import BodyContactResult, PipeBodyContact, scatter_pairs
from ..contact import (
    ContactState,
    WallContact,
    axis_angle,
    high_side_angle,
    radial_offset,
    rotation_matrices,
    rotation_minimising_frames,
    rotation_vectors,
    tributary_length,
    unwrap_near,
    wrap_rotation_vectors,
)
from ..errors import ConfigError, ModelError, SolverError
from ..surface import Drawworks, TopDrive
from .geometry import StringGeometry
from .lumped import DriveState, FluidField
from .section_damping import SectionDamping

GRAVITY = 9.80665  # m/s^2
_E_Z = np.array([0.0, 0.0, 1.0])  # down in north-east-down

TOP_AXIAL = ("block", "fixed", "free")
TOP_ROTATION = ("speed", "torque", "fixed", "free")
REFERENCES = ("straight", "curved")

#: Forward-difference steps of the block Jacobian: positions [m], rotations [rad],
#: velocities [m/s], angular velocities [rad/s].
_EPS_Q = (1e-8, 1e-8)
_EPS_QT = (1e-6, 1e-6)
#: Elements whose pipe body is closer to the wall than this are differentiated [m].
_ACTIVE_GAP = 1.0e-6


# ------------------------------------------------------------------------------ inputs
@dataclass(frozen=True)
class BeamDamping:
    """Structural (section) and fluid damping of the beam string.

    Parameters
    ----------
    axial_ratio, torsional_ratio : float
        Modal damping ratio [-] of the first axial / torsional mode of the fixed-free string,
        from ``beta = 2 zeta / omega_1``, ``omega_1 = pi c / (2 L)``.
    bending_ratio : float
        Damping ratio [-] of bending at ``bending_frequency`` (shear is not damped: see
        :func:`damping_coefficients`).
    bending_frequency : float
        [Hz], e.g. the rotary speed.
    fluid_lateral, fluid_axial : float
        Viscous drag of the mud on lateral / axial motion [N s/m per m of string].
    fluid_torsional : float
        Viscous drag on rotation [N m s/rad per m of string].
    """

    axial_ratio: float = 0.01
    torsional_ratio: float = 0.01
    bending_ratio: float = 0.02
    bending_frequency: float = 1.0
    fluid_lateral: float = 0.0
    fluid_axial: float = 0.0
    fluid_torsional: float = 0.0

    def __post_init__(self):
        for name in ("axial_ratio", "torsional_ratio", "bending_ratio", "fluid_lateral",
                     "fluid_axial", "fluid_torsional"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value >= 0.0):
                raise ConfigError(f"{name} must be >= 0, got {value}", key=f"damping.{name}")
        if not (np.isfinite(self.bending_frequency) and self.bending_frequency > 0.0):
            raise ConfigError(f"bending_frequency must be > 0 Hz, got {self.bending_frequency}",
                              key="damping.bending_frequency")


@dataclass(frozen=True)
class Imbalance:
    """An eccentric mass rotating with a string node (a bent sub, a worn stabiliser, a motor).

    Parameters
    ----------
    node : int
        String node (0 top ... n bit; negative counts from the bit).
    mass : float
        Imbalance mass [kg].
    eccentricity : float
        Its distance from the pipe axis [m].
    phase : float
        Direction in the node's initial cross-section frame, from its y axis [rad].
    """

    node: int
    mass: float
    eccentricity: float
    phase: float = 0.0

    def __post_init__(self):
        if not (self.mass > 0.0 and self.eccentricity > 0.0):
            raise ConfigError("imbalance mass and eccentricity must be > 0",
                              key="imbalance")


@dataclass(frozen=True)
class Support:
    """Constraints on one node in its initial frame (x = path tangent), for checks and tests.

    Parameters
    ----------
    node : int
        String node (negative counts from the bit).
    translation, rotation : tuple of 3 bool
        Constrained displacement along / rotation about (tangent, normal, binormal).
    """

    node: int
    translation: tuple = (True, True, True)
    rotation: tuple = (True, True, True)


def shear_coefficient(outer_diameter, inner_diameter, poisson_ratio):
    """Timoshenko shear coefficient of a hollow circular section, eq. (1) (Cowper 1966).

    Parameters
    ----------
    outer_diameter, inner_diameter : array_like
        [m].
    poisson_ratio : array_like
        [-].

    Returns
    -------
    numpy.ndarray
        ``k`` [-] (0.886 for a solid circle with nu = 0.3, ~0.53 for a thin tube).
    """
    m = np.asarray(inner_diameter, dtype=float) / np.asarray(outer_diameter, dtype=float)
    nu = np.asarray(poisson_ratio, dtype=float)
    a = (1.0 + m * m) ** 2
    return 6.0 * (1.0 + nu) * a / ((7.0 + 6.0 * nu) * a + (20.0 + 12.0 * nu) * m * m)


def section_matrices(geometry: StringGeometry):
    """Per-element section stiffness diagonal and inertia of eq. (1).

    Returns
    -------
    stiffness : numpy.ndarray, shape (n, 6)
        ``(EA, kGA, kGA, GJ, EI, EI)`` [N, N, N, N m^2, N m^2, N m^2].
    inertia : numpy.ndarray, shape (n, 3)
        ``rho (J, I, I)`` per length [kg m].
    """
    g = geometry
    e = np.asarray(g.youngs_modulus, dtype=float)
    shear = np.asarray(g.shear_modulus, dtype=float)
    area = np.asarray(g.axial_stiffness, dtype=float) / e
    nu = e / (2.0 * shear) - 1.0
    k = shear_coefficient(g.outer_diameter, g.inner_diameter, np.clip(nu, 0.0, 0.5))
    stiffness = np.column_stack([g.axial_stiffness, k * shear * area, k * shear * area,
                                 g.torsional_stiffness, g.bending_stiffness,
                                 g.bending_stiffness])
    polar = np.asarray(g.polar_inertia, dtype=float)
    inertia = np.column_stack([polar, 0.5 * polar, 0.5 * polar])
    return stiffness, inertia


def damping_coefficients(geometry: StringGeometry, damping: BeamDamping) -> np.ndarray:
    """Stiffness-proportional damping factors ``beta`` per strain component [s], shape (6,).

    Axial and torsional from the first fixed-free mode of the whole string,
    ``omega_1 = pi c / (2 L)`` with the length-weighted wave speed ``c``; bending at
    ``bending_frequency``.  Shear gets none: the shear strain of a 2-node element also holds
    the angle between its node axes and its chord, and a spinning string turns that angle at
    the rotary speed, so stiffness-proportional shear damping dissipated 19 kW at 60 rpm on
    the friction-test well (3.1 kN m, a third of the torque; bending 0.2 kW) through strains
    that are not the pipe's.  The shear modes are far above the drilling band and are damped
    by the integrator's numerical dissipation (rho_inf 0.6).
    """
    g = geometry
    length = float(np.sum(g.element_length))
    c_axial = np.sum(g.element_length * np.sqrt(g.axial_stiffness / g.linear_mass)) / length
    c_torsion = np.sum(g.element_length * np.sqrt(g.torsional_stiffness / g.polar_inertia)
                       ) / length
    w_axial = np.pi * c_axial / (2.0 * length)
    w_torsion = np.pi * c_torsion / (2.0 * length)
    w_bend = 2.0 * np.pi * damping.bending_frequency
    b_bend = 2.0 * damping.bending_ratio / w_bend
    return np.array([2.0 * damping.axial_ratio / w_axial, 0.0, 0.0,
                     2.0 * damping.torsional_ratio / w_torsion, b_bend, b_bend])


def initial_frames(geometry: StringGeometry, first_normal=None) -> np.ndarray:
    """Node frames on the well path (x = tangent), rotation minimising, shape (n+1, 3, 3).

    Parameters
    ----------
    geometry : StringGeometry
    first_normal : array_like, shape (3,), optional
        The first frame's y axis (projected normal to the tangent); default the high side of
        the hole (against gravity), or north in a vertical hole.
    """
    t0 = np.asarray(geometry.node_tangent[0], dtype=float)
    if first_normal is None:
        up = -_E_Z + t0[2] * t0
        if np.linalg.norm(up) < 1e-9:
            up = np.array([1.0, 0.0, 0.0]) - t0[0] * t0
    else:
        up = np.asarray(first_normal, dtype=float)
    return rotation_minimising_frames(geometry.node_tangent, first_normal=up)


def straight_reference(geometry: StringGeometry):
    """The unstressed straight reference: nodes on the x axis at the elements' md lengths.

    Exudyn's beam measures the axial strain along the arc of constant curvature between its
    nodes (measured: an element of length ``L`` whose nodes lie on an arc of length ``L``
    has zero axial strain, one given the chord length is stretched by ``kappa^2 L^2 / 24``),
    so the beam lengths are the md lengths of the elements, not their chords.

    Returns
    -------
    positions : numpy.ndarray, shape (n+1, 3)
        [m].
    lengths : numpy.ndarray, shape (n,)
        Element lengths along the path [m] (the beam lengths).
    """
    length = np.asarray(geometry.element_length, dtype=float).copy()
    if np.any(length <= 0.0):
        raise ModelError("two string nodes coincide; the beam elements need positive length")
    x = np.concatenate([[0.0], np.cumsum(length)])
    return np.column_stack([x, np.zeros_like(x), np.zeros_like(x)]), length


# ------------------------------------------------------------------------------ model
@dataclass
class Timers:
    """Wall-clock seconds spent in the user functions (cost split of a run)."""

    force: float = 0.0
    jacobian: float = 0.0
    force_calls: int = 0
    jacobian_calls: int = 0


class BeamStringModel:
    """Equations of the 3-D beam drill string (the loads of the one ``GenericODE2``).

    Parameters
    ----------
    geometry : StringGeometry
        The discretised string; node 0 at the top.
    wall_contact : bool
        Contact with the borehole wall at every node.
    contact : WallContact, optional
        Contact and friction setup (penalty law, friction law and factors, contact radii);
        default ``WallContact(geometry)``; refused (ConfigError) with ``wall_contact=False``.
    body_contact : bool or PipeBodyContact
        Wall contact of the pipe body at the middle of every element
        (:class:`exudrill.body_contact.PipeBodyContact`); True builds the default one on
        ``contact`` (only with wall contact), False leaves the pipe body out.
    section_damping : bool
        Apply the structural damping of ``damping`` as strain-rate loads
        (:mod:`exudrill.string.section_damping`; Exudyn's beam ignores the section damping
        matrix).  Off by default: the static start does not hold its steady loads (a start
        transient, docs/beam_string.md sec. 1); False leaves only the fluid and the
        integrator's damping.
    friction : bool
        Wall friction on (with ``contact.friction_law``).
    top_axial : {"block", "fixed", "free"}
        Axial support of node 0: drill line spring to the block set-point, constraint, none.
    top_rotation : {"speed", "torque", "fixed", "free"}
        Rotation of node 0: PI speed controller, prescribed torque, constraint, none.
    top_drive : TopDrive, optional
        Inertia [kg m^2] and PI gains of the top drive (``surface.TopDrive()``).
    drawworks : Drawworks, optional
        Drill line stiffness [N/m], damping [N s/m] and block mass [kg].
    top_torque : float or callable, optional
        Prescribed surface torque [N m] (``top_rotation="torque"``): a number or ``f(t)``.
    supports : sequence of Support, optional
        Replace the top boundary by these constraints (checks: cantilever, simple support).
    bit_law : object, optional
        Bit law of :mod:`exudrill.bit` (``evaluate(wob, omega)``); default depth-of-cut.
    bottom_contact : BottomContact, optional
        Penalty contact with the hole bottom.
    hole_depth : float, optional
        md of the hole bottom [m]; None: the bit is off bottom.
    bit_force : float
        Prescribed axial force pushing the bit up the hole [N] (a WOB in statics, the
        compression of a buckling check); ramped with the loads.
    bit_torque : float
        Prescribed torque on bit [N m], opposing positive rotation.
    damping : BeamDamping, optional
    fluid : FluidField, optional
        Per-node mud densities [kg/m^3] and fluid loads; default none (in air).
    gravity : float
        [m/s^2].
    imbalances : sequence of Imbalance
    reference : {"straight", "curved"}
        Unstressed straight reference (bending to the well curvature is real) or the
        stress-free curved reference (for comparison).
    point_loads : array_like, shape (n+1, 3), optional
        Extra constant forces on the nodes, global components [N] (checks, imperfections).
    first_normal : array_like, shape (3,), optional
        y axis of node 0's cross-section frame (see :func:`initial_frames`).
    initial_offset : array_like, shape (n+1, 3), optional
        Displacement of the initial node positions from the well path [m] (e.g. onto the low
        side of the hole, where the static solution will be); node 0 keeps its place.
    ramp_time : float
        Gravity, prescribed bit loads, point loads and imbalances grow linearly over
        ``[0, ramp_time]`` [s]; 0 applies them at once.
    """

    def __init__(self, geometry: StringGeometry, *, wall_contact: bool = True,
                 contact: WallContact | None = None, body_contact=False,
                 section_damping: bool = False, friction: bool = True,
                 top_axial: str = "block", top_rotation: str = "speed",
                 top_drive: TopDrive | None = None, drawworks: Drawworks | None = None,
                 top_torque=0.0, supports=None, bit_law=None,
                 bottom_contact: BottomContact | None = None, hole_depth=None,
                 bit_force: float = 0.0, bit_torque: float = 0.0,
                 damping: BeamDamping | None = None, fluid: FluidField | None = None,
                 gravity: float = GRAVITY, imbalances=(), reference: str = "straight",
                 point_loads=None, initial_offset=None, first_normal=None,
                 ramp_time: float = 0.0):
        if not isinstance(geometry, StringGeometry):
            raise ModelError("geometry must be a StringGeometry")
        if geometry.element_count < 1:
            raise ModelError("the beam string needs at least one element")
        if top_axial not in TOP_AXIAL:
            raise ConfigError(f"top_axial must be one of {', '.join(TOP_AXIAL)}, got "
                              f"{top_axial!r}", key="top_axial")
        if top_rotation not in TOP_ROTATION:
            raise ConfigError(f"top_rotation must be one of {', '.join(TOP_ROTATION)}, got "
                              f"{top_rotation!r}", key="top_rotation")
        if reference not in REFERENCES:
            raise ConfigError(f"reference must be one of {', '.join(REFERENCES)}, got "
                              f"{reference!r}", key="reference")
        if not (np.isfinite(ramp_time) and ramp_time >= 0.0):
            raise ConfigError(f"ramp_time must be >= 0 s, got {ramp_time}", key="ramp_time")
        g = geometry
        nn = g.node_count
        self.geometry = g
        self.node_count = nn
        self.gravity = float(gravity)
        self.reference = reference
        self.ramp_time = float(ramp_time)
        self.top_axial = top_axial
        self.top_rotation = top_rotation
        self.top_drive = top_drive if top_drive is not None else TopDrive()
        self.drawworks = drawworks if drawworks is not None else Drawworks()
        self.top_torque = top_torque
        self.supports = None if supports is None else tuple(supports)
        self.bit_law = bit_law if bit_law is not None else DepthOfCutLaw(0.5 * g.bit_diameter)
        self.bottom_contact = bottom_contact if bottom_contact is not None else BottomContact()
        self.bit_force = float(bit_force)
        self.bit_torque = float(bit_torque)
        self.damping = damping if damping is not None else BeamDamping()
        self.fluid = fluid if fluid is not None else FluidField(nn, 0.0)
        if self.fluid.density_outside.shape != (nn,):
            raise ModelError(f"fluid field has {self.fluid.density_outside.size} nodes, the "
                             f"string {nn}")
        self.wall_contact = bool(wall_contact)
        if contact is not None and not self.wall_contact:
            # the two say opposite things; refusing is safer than guessing which one is meant
            raise ConfigError("contact given with wall_contact=False: pass wall_contact=True "
                              "to use it, or leave contact out", key="contact")
        self.contact = contact if contact is not None else (
            WallContact(g) if wall_contact else None)
        self.friction = bool(friction)
        self.imbalances = tuple(imbalances)
        for imbalance in self.imbalances:
            if not -nn <= imbalance.node < nn:
                raise ConfigError(f"imbalance node {imbalance.node} outside 0..{nn - 1}",
                                  key="imbalance.node")
        self.point_loads = np.zeros((nn, 3))
        if point_loads is not None:
            try:
                self.point_loads[:] = np.asarray(point_loads, dtype=float)
            except ValueError:
                raise ConfigError(f"point_loads must have shape ({nn}, 3)",
                                  key="point_loads") from None
        #: Extra constant moments on the nodes, global components [N m] (ramped like
        #: ``point_loads``; the stiff-string solve freezes friction moments here).
        self.point_moments = np.zeros((nn, 3))
        #: Generalized loads that hold the initial configuration in equilibrium, released as
        #: the other loads ramp in (set by :func:`solve_static`), shape (n+1, 6).
        self.holding_loads = np.zeros((nn, 6))
        self.state = DriveState(bottom_md=np.inf if hole_depth is None else float(hole_depth))
        #: Prescribed slip for the friction direction in statics: (axial velocity [m/s],
        #: rotary speed [rad/s]), or None to use the node velocities.
        self.static_slip = None
        self.timers = Timers()

        self.frames = initial_frames(g, first_normal)
        self.position0 = np.asarray(g.node_position, dtype=float).copy()
        self.initial_offset = np.zeros((nn, 3))
        if initial_offset is not None:
            try:
                self.initial_offset[:] = np.asarray(initial_offset, dtype=float)
            except ValueError:
                raise ConfigError(f"initial_offset must have shape ({nn}, 3)",
                                  key="initial_offset") from None
            self.initial_offset[0] = 0.0
        self.tangent0 = self.frames[:, :, 0].copy()
        self.tributary = tributary_length(g.element_length)
        self.stiffness, self.inertia = section_matrices(g)
        self.beta = damping_coefficients(g, self.damping)
        if reference == "straight":
            self.reference_position, self.element_length = straight_reference(g)
            self.reference_rotation = np.zeros((nn, 3))
        else:
            self.reference_position = self.position0.copy()
            self.element_length = np.linalg.norm(np.diff(self.position0, axis=0), axis=1)
            self.reference_rotation = rotation_vectors(self.frames)
        self.initial_rotation = rotation_vectors(self.frames)
        if isinstance(body_contact, PipeBodyContact):
            if self.contact is None:
                raise ConfigError("body_contact needs wall contact", key="body_contact")
        elif body_contact is None or isinstance(body_contact, (bool, np.bool_)):
            body_contact = (PipeBodyContact(g, self.contact, element_length=self.element_length)
                            if body_contact and self.contact is not None else None)
        else:
            raise ConfigError(f"body_contact must be true, false or a PipeBodyContact, got "
                              f"{body_contact!r}", key="body_contact")
        self.body_contact = body_contact
        self.section_damping = (
            SectionDamping(self.element_length, self.beta[None, :] * self.stiffness)
            if section_damping and np.any(self.beta > 0.0) else None)
        #: Per-node loads of the element-coupled terms at the last full force evaluation
        #: (kept so that the Jacobian's differences can reuse that evaluation), or None.
        self.last_coupled_loads = None
        area_outside = np.asarray(g.internal_area + g.linear_mass / g.material_density)
        self._mass_nodes = _lump(g.linear_mass * g.element_length)
        self._area_inside_nodes = _lump(g.internal_area * g.element_length)
        self._area_outside_nodes = _lump(area_outside * g.element_length)
        self._fluid_version = -1
        self._weight = np.zeros((nn, 3))
        self._update_weight()
        self._imbalance_nodes = np.array([i.node % nn for i in self.imbalances], dtype=int)
        self._imbalance_mass = np.array([i.mass for i in self.imbalances], dtype=float)
        self._imbalance_r = np.array([i.eccentricity * np.array([0.0, np.cos(i.phase),
                                                                 np.sin(i.phase)])
                                      for i in self.imbalances]).reshape(-1, 3)
        size = 6 * nn
        self._all_nodes = np.arange(nn)
        self._stacked_nodes = np.tile(self._all_nodes, 13)
        self._jac_indptr = np.arange(0, 6 * size + 1, 6)
        self._jac_cols = (6 * (np.arange(size) // 6))[:, None] + np.arange(6)[None, :]
        self._jac_cols = self._jac_cols.reshape(-1)

    # ------------------------------------------------------------------ helpers
    @property
    def top_has_drive(self) -> bool:
        return self.supports is None

    @property
    def has_block(self) -> bool:
        """True when node 0 hangs on the drill line (and carries the travelling block)."""
        return self.supports is None and self.top_axial == "block"

    @property
    def total_length(self) -> float:
        return float(np.sum(self.geometry.element_length))

    def _update_weight(self):
        """Node weight vectors from the fluid densities (effective-tension form) [N]."""
        f = self.fluid
        w = self.gravity * (self._mass_nodes + f.density_inside * self._area_inside_nodes
                            - f.density_outside * self._area_outside_nodes)
        self._weight = w[:, None] * _E_Z[None, :]
        if self.has_block and self.drawworks.block_mass > 0.0:
            self._weight[0] += self.drawworks.block_mass * self.gravity * _E_Z
        self._fluid_version = f.version

    def load_factor(self, t: float) -> float:
        """Ramp factor of gravity, bit loads and imbalances at time / load parameter ``t``."""
        if self.ramp_time <= 0.0:
            return 1.0
        return float(min(max(t / self.ramp_time, 0.0), 1.0))

    def node_weight(self) -> np.ndarray:
        """Buoyed node weights [N] (vertical, positive down), shape (n+1,)."""
        if self._fluid_version != self.fluid.version:
            self._update_weight()
        return self._weight[:, 2].copy()

    def configuration(self, q):
        """Positions (n+1, 3) [m] and rotation matrices (n+1, 3, 3) of coordinates ``q``."""
        q = np.asarray(q, dtype=float).reshape(-1, 6)
        return (self.reference_position + q[:, :3],
                rotation_matrices(self.reference_rotation + q[:, 3:]))

    def initial_coordinates(self) -> np.ndarray:
        """Coordinates of the string lying on the well path, shape (6 (n+1),)."""
        q = np.zeros((self.node_count, 6))
        q[:, :3] = self.position0 + self.initial_offset - self.reference_position
        if self.reference == "straight":
            q[:, 3:] = self.initial_rotation
        return q.reshape(-1)

    def contact_state(self, q, qt=None) -> ContactState | None:
        """Wall contact of all nodes for coordinates ``q`` and velocities ``qt``."""
        if self.contact is None:
            return None
        x, rot = self.configuration(q)
        qt = np.zeros_like(np.asarray(q, float)) if qt is None else np.asarray(qt, float)
        qt = qt.reshape(-1, 6)
        omega = np.einsum("nij,nj->ni", rot, qt[:, 3:])
        slip = self.static_slip
        return self.contact.evaluate(
            x, qt[:, :3], omega, friction=self.friction,
            prescribed_axial_velocity=None if slip is None else slip[0],
            prescribed_rotation_rate=None if slip is None else slip[1])

    def body_contact_state(self, q, qt=None) -> BodyContactResult | None:
        """Mid-span wall contact of all elements for coordinates ``q`` and velocities ``qt``."""
        if self.body_contact is None:
            return None
        q6 = np.asarray(q, dtype=float).reshape(-1, 6)
        qt6 = np.zeros_like(q6) if qt is None else np.asarray(qt, float).reshape(-1, 6)
        x, rot = self.configuration(q6)
        omega = np.einsum("nij,nj->ni", rot, qt6[:, 3:])
        return self._pair_results(x[:-1], x[1:], rot[:-1], rot[1:], qt6[:-1, :3], qt6[1:, :3],
                                  omega[:-1], omega[1:], slice(None))[2]

    @property
    def has_coupled_loads(self) -> bool:
        """True when some loads couple the two nodes of an element (pipe-body contact,
        section damping)."""
        return self.body_contact is not None or self.section_damping is not None

    def _pair_results(self, xi, xj, rot_i, rot_j, vi, vj, wi, wj, elements, *,
                      damping: bool = True):
        """Generalized loads of the element-coupled terms on both nodes of element rows.

        Returns ``(g_i, g_j, body)``: global forces and body-frame moments, shape (m, 6) each,
        and the :class:`BodyContactResult` (or None).  ``damping=False`` leaves out the
        section damping (its Jacobian is analytic).
        """
        rows = xi.shape[0]
        load_i = np.zeros((rows, 6))
        load_j = np.zeros((rows, 6))
        body = None
        if self.body_contact is not None:
            slip = self.static_slip
            body = self.body_contact.evaluate_pairs(
                xi, xj, rot_i[:, :, 0], rot_j[:, :, 0], vi, vj, wi, wj, elements,
                friction=self.friction,
                prescribed_axial_velocity=None if slip is None else slip[0],
                prescribed_rotation_rate=None if slip is None else slip[1])
            load_i += body.load_i
            load_j += body.load_j
        if damping and self.section_damping is not None:
            damp_i, damp_j = self.section_damping.pair_loads(xi, xj, rot_i, rot_j, vi, vj, wi,
                                                             wj, elements)
            load_i += damp_i
            load_j += damp_j
        # moments to the node frames, as Exudyn's rotation coordinates expect
        load_i[:, 3:] = np.einsum("nji,nj->ni", rot_i, load_i[:, 3:])
        load_j[:, 3:] = np.einsum("nji,nj->ni", rot_j, load_j[:, 3:])
        return load_i, load_j, body

    def _pair_frames(self, q_pair, elements):
        """Node positions and rotation matrices of rows of node-pair coordinates."""
        first = np.asarray(elements)
        qi, qj = q_pair[:, :6], q_pair[:, 6:]
        xi = np.take(self.reference_position, first, axis=0) + qi[:, :3]
        xj = np.take(self.reference_position, first + 1, axis=0) + qj[:, :3]
        if self.reference_rotation.any():
            rot_i = rotation_matrices(np.take(self.reference_rotation, first, axis=0) + qi[:, 3:])
            rot_j = rotation_matrices(np.take(self.reference_rotation, first + 1, axis=0)
                                      + qj[:, 3:])
        else:
            rot_i = rotation_matrices(qi[:, 3:])
            rot_j = rotation_matrices(qj[:, 3:])
        return xi, xj, rot_i, rot_j

    def _pair_rows(self, q_pair, qt_pair, elements, *, damping: bool = True):
        """:meth:`_pair_results` for rows of stacked node-pair coordinates, shape (m, 12)."""
        first = np.asarray(elements)
        xi, xj, rot_i, rot_j = self._pair_frames(q_pair, first)
        wi = np.einsum("nij,nj->ni", rot_i, qt_pair[:, 3:6])
        wj = np.einsum("nij,nj->ni", rot_j, qt_pair[:, 9:12])
        return self._pair_results(xi, xj, rot_i, rot_j, qt_pair[:, :3], qt_pair[:, 6:9], wi, wj,
                                  first, damping=damping)

    # ------------------------------------------------------------------ set-points
    def theta_setpoint(self, t):
        s = self.state
        return s.theta_setpoint + s.speed_setpoint * (t - s.reference_time)

    def hook_setpoint(self, t):
        s = self.state
        return s.hook_position + s.hook_velocity * (t - s.reference_time)

    def _line_force_rows(self, t, x, v):
        """Drill-line force [N] for rows of node-0 positions ``x`` and velocities ``v``."""
        t0 = self.tangent0[0]
        u0 = (x - self.position0[0]) @ t0
        s = self.state
        return (self.drawworks.line_stiffness * (u0 - self.hook_setpoint(t))
                + self.drawworks.line_damping * (v @ t0 - s.hook_velocity))

    def _drive_torque_rows(self, t, rot, omega_axial):
        """Top-drive torque [N m] for rows of node-0 rotations and axial angular velocities."""
        if self.top_rotation == "torque":
            value = self.top_torque(t) if callable(self.top_torque) else self.top_torque
            return np.full(rot.shape[0], float(value))
        if self.top_rotation != "speed":
            return np.zeros(rot.shape[0])
        theta_sp = self.theta_setpoint(t)
        theta = unwrap_near(axis_angle(self.frames[0], rot), theta_sp)
        c = self.top_drive.controller
        # the same saturated PI as the lumped string (surface.SpeedController): the integrator
        # is theta_sp - theta minus the windup removed while the drive was at its limit
        raw_torque = (c.proportional_gain * (self.state.speed_setpoint - omega_axial)
                      + c.integral_gain * (theta_sp - theta - self.state.windup))
        return np.clip(raw_torque, -c.torque_limit, c.torque_limit)

    def top_angle(self, q) -> float:
        """Rotation of node 0 about the path since the start [rad], unwrapped near the
        top-drive angle set-point."""
        q = np.asarray(q, float).reshape(-1, 6)
        rot = rotation_matrices(self.reference_rotation[:1] + q[:1, 3:])
        theta_sp = self.theta_setpoint(self.state.reference_time)
        return float(unwrap_near(axis_angle(self.frames[0], rot[0]), theta_sp))

    def _bit_penetration_rows(self, x, v):
        t_bit = self.tangent0[-1]
        md = self.geometry.node_md[-1] + (x - self.position0[-1]) @ t_bit
        return md - self.state.bottom_md, v @ t_bit

    def line_force(self, t, q, qt) -> float:
        """Drill-line force pulling node 0 up the hole [N] (``top_axial="block"``)."""
        q = np.asarray(q, float).reshape(-1, 6)
        qt = np.asarray(qt, float).reshape(-1, 6)
        x0 = self.reference_position[:1] + q[:1, :3]
        return float(self._line_force_rows(t, x0, qt[:1, :3])[0])

    def drive_torque(self, t, q, qt) -> float:
        """Torque of the top drive on node 0 about the path [N m] (positive clockwise)."""
        q = np.asarray(q, float).reshape(-1, 6)
        qt = np.asarray(qt, float).reshape(-1, 6)
        rot = rotation_matrices(self.reference_rotation[:1] + q[:1, 3:])
        return float(self._drive_torque_rows(t, rot, qt[:1, 3])[0])

    def bit_penetration(self, q, qt):
        """Bit position below the hole bottom [m] and its rate [m/s] along the path."""
        q = np.asarray(q, float).reshape(-1, 6)
        qt = np.asarray(qt, float).reshape(-1, 6)
        x = self.reference_position[-1:] + q[-1:, :3]
        pen, rate = self._bit_penetration_rows(x, qt[-1:, :3])
        return float(pen[0]), float(rate[0])

    # ------------------------------------------------------------------ force function
    def node_forces(self, t, q, qt, nodes=None) -> np.ndarray:
        """Generalized forces of all loads: global forces and body-frame torques.

        Parameters
        ----------
        t : float
            Time (or load parameter) [s].
        q, qt : array_like, shape (m, 6) or flat
            Coordinates and velocities of ``m`` rows.
        nodes : array_like of int, optional
            String node of each row (default: the rows are nodes 0..n).  Every load depends
            only on its own node, so the rows may repeat nodes: the Jacobian evaluates all
            perturbed states in one call this way.

        Returns
        -------
        numpy.ndarray, shape (m, 6)
        """
        q = np.asarray(q, dtype=float).reshape(-1, 6)
        qt = np.asarray(qt, dtype=float).reshape(-1, 6)
        rows = q.shape[0]
        last = self.node_count - 1
        if nodes is None:
            if rows != self.node_count:
                raise ModelError(f"expected {self.node_count} nodes, got {rows}")
            sel = slice(None)
            top = np.array([0])
            bit = np.array([last])
        else:
            nodes = np.asarray(nodes)
            sel = nodes
            top = np.flatnonzero(nodes == 0)
            bit = np.flatnonzero(nodes == last)
        if self._fluid_version != self.fluid.version:
            self._update_weight()
        factor = self.load_factor(t)
        x = _rows_of(self.reference_position, sel) + q[:, :3]
        # the straight reference has zero reference rotations: skip the add
        rot = rotation_matrices(q[:, 3:] if not self.reference_rotation.any() else
                                _rows_of(self.reference_rotation, sel) + q[:, 3:])
        v = qt[:, :3]
        omega_body = qt[:, 3:]
        axis = rot[:, :, 0]
        force = _rows_of(self._weight, sel)
        if self.point_loads.any():
            force = force + _rows_of(self.point_loads, sel)
        force = factor * force
        body = np.zeros((rows, 3))
        moment = None
        if self.contact is not None:
            omega = np.einsum("nij,nj->ni", rot, omega_body)
            slip = self.static_slip
            st = self.contact.evaluate(
                x, v, omega, friction=self.friction, nodes=nodes,
                prescribed_axial_velocity=None if slip is None else slip[0],
                prescribed_rotation_rate=None if slip is None else slip[1])
            force += st.force
            moment = st.moment
        d = self.damping
        f = self.fluid
        tributary = _rows_of(self.tributary, sel)
        axial_v = np.einsum("ij,ij->i", v, axis)
        if d.fluid_lateral > 0.0:
            force -= (d.fluid_lateral * tributary)[:, None] * (v - axial_v[:, None] * axis)
        if d.fluid_axial > 0.0 or f.axial_drag_per_length.any():
            axial_load = tributary * (_rows_of(f.axial_drag_per_length, sel)
                                      - d.fluid_axial * axial_v)
            force += axial_load[:, None] * axis
        body[:, 0] += tributary * (_rows_of(f.torque_drag_per_length, sel)
                                   - d.fluid_torsional * omega_body[:, 0])
        if self.top_has_drive:
            if self.top_axial == "block":
                force[top] -= self._line_force_rows(t, x[top], v[top])[:, None] * self.tangent0[0]
            body[top, 0] += self._drive_torque_rows(t, rot[top], omega_body[top, 0])
        bit_axis = self.tangent0[-1]
        if np.isfinite(self.state.bottom_md):
            pen, rate = self._bit_penetration_rows(x[bit], v[bit])
            wob, _, _ = self.bottom_contact.force(pen, rate)
            force[bit] -= wob[:, None] * bit_axis
            body[bit, 0] += self.bit_law.evaluate(wob, omega_body[bit, 0]).torque
        if self.bit_force or f.bit_pressure_force:
            force[bit] -= (factor * self.bit_force + f.bit_pressure_force) * bit_axis
        if self.bit_torque:
            body[bit, 0] -= factor * self.bit_torque
        for node, mass, radius in zip(self._imbalance_nodes, self._imbalance_mass,
                                      self._imbalance_r, strict=True):
            k = np.array([node]) if nodes is None else np.flatnonzero(nodes == node)
            r = rot[k] @ radius
            w = np.einsum("nij,nj->ni", rot[k], omega_body[k])
            centrifugal = (np.einsum("ij,ij->i", w, w)[:, None] * r
                           - np.einsum("ij,ij->i", w, r)[:, None] * w)
            force[k] += factor * mass * centrifugal
        out = np.empty((rows, 6))
        out[:, :3] = force
        out[:, 3:] = body
        if moment is not None:
            out[:, 3:] += np.einsum("nji,nj->ni", rot, moment)
        if factor < 1.0 and self.holding_loads.any():
            out += (1.0 - factor) * _rows_of(self.holding_loads, sel)
        if self.point_moments.any():
            out[:, 3:] += factor * np.einsum("nji,nj->ni", rot,
                                             _rows_of(self.point_moments, sel))
        if nodes is None and self.has_coupled_loads:
            # element-coupled loads only on the whole string: the Jacobian's stacked rows
            # (nodes given) differentiate them separately (_coupled_jacobian_blocks)
            omega = np.einsum("nij,nj->ni", rot, omega_body)
            load_i, load_j, _ = self._pair_results(x[:-1], x[1:], rot[:-1], rot[1:], v[:-1],
                                                   v[1:], omega[:-1], omega[1:], slice(None))
            coupled = scatter_pairs(load_i, load_j)
            out += coupled
            self.last_coupled_loads = coupled
        return out

    def generalized_force(self, t, q, qt) -> np.ndarray:
        """Right-hand side of the GenericODE2, flat (6 (n+1),)."""
        start = time.perf_counter()
        out = self.node_forces(t, q, qt).reshape(-1)
        self.timers.force += time.perf_counter() - start
        self.timers.force_calls += 1
        return out

    def force_jacobian_blocks(self, t, q, qt):
        """Block-diagonal derivatives of :meth:`node_forces` by vectorised differences.

        Returns
        -------
        d_q, d_qt : numpy.ndarray, shape (n+1, 6, 6)
            ``d f_i / d q_i`` and ``d f_i / d qt_i`` per node (rows: force components).
        """
        nn = self.node_count
        q = np.asarray(q, dtype=float).reshape(nn, 6)
        qt = np.asarray(qt, dtype=float).reshape(nn, 6)
        stacked_q = np.broadcast_to(q, (13, nn, 6)).copy()
        stacked_qt = np.broadcast_to(qt, (13, nn, 6)).copy()
        for k in range(6):
            stacked_q[1 + k, :, k] += _EPS_Q[k // 3]
            stacked_qt[7 + k, :, k] += _EPS_QT[k // 3]
        forces = self.node_forces(t, stacked_q, stacked_qt, self._stacked_nodes)
        forces = forces.reshape(13, nn, 6)
        base = forces[0]
        steps_q = np.repeat(np.asarray(_EPS_Q), 3)
        steps_qt = np.repeat(np.asarray(_EPS_QT), 3)
        d_q = np.transpose(forces[1:7] - base, (1, 2, 0)) / steps_q
        d_qt = np.transpose(forces[7:13] - base, (1, 2, 0)) / steps_qt
        return d_q, d_qt

    def _combined_jacobian_blocks(self, t, q, qt, factor_q, factor_qt,
                                  base_forces=None) -> np.ndarray:
        """``f_q df/dq + f_qt df/dqt`` per node, shape (n+1, 6, 6), by directional differences.

        Exudyn needs only this combination, so each column ``k`` is one difference along
        ``(f_q e_k, f_qt e_k)``: 7 stacked copies of the string (the state and 6 directions)
        instead of 13.  The step ``s`` keeps both perturbations within the single-coordinate
        steps ``_EPS_Q``, ``_EPS_QT``; the round-off error relative to the combined derivative
        is then no larger than that of the separate differences.  ``base_forces``, the forces
        at ``(t, q, qt)`` when already known (flat or (n+1, 6)), saves the first copy.
        """
        nn = self.node_count
        q = np.asarray(q, dtype=float).reshape(nn, 6)
        qt = np.asarray(qt, dtype=float).reshape(nn, 6)
        fq, fqt = abs(float(factor_q)), abs(float(factor_qt))
        if fq == 0.0 and fqt == 0.0:
            return np.zeros((nn, 6, 6))
        steps = np.empty(6)
        for k in range(6):
            steps[k] = min(_EPS_Q[k // 3] / fq if fq else np.inf,
                           _EPS_QT[k // 3] / fqt if fqt else np.inf)
        first = 0 if base_forces is None else 1  # copy 0 is the unperturbed state
        copies = 7 - first
        stacked_q = np.empty((copies, nn, 6))
        stacked_q[:] = q
        stacked_qt = np.empty((copies, nn, 6))
        stacked_qt[:] = qt
        for k in range(6):
            stacked_q[1 + k - first, :, k] += steps[k] * float(factor_q)
            stacked_qt[1 + k - first, :, k] += steps[k] * float(factor_qt)
        rows = self._stacked_rows(copies)
        forces = self.node_forces(t, stacked_q.reshape(-1, 6), stacked_qt.reshape(-1, 6),
                                  rows).reshape(copies, nn, 6)
        base = forces[0] if base_forces is None else np.asarray(base_forces).reshape(nn, 6)
        perturbed = forces[1 - first:]
        perturbed -= base
        return np.transpose(perturbed, (1, 2, 0)) / steps

    def _coupled_jacobian_blocks(self, t, q, qt, factor_q, factor_qt):
        """``f_q dg/dq + f_qt dg/dqt`` of the element-coupled loads ``g``, where they act.

        Pipe-body contact: the same directional differences as
        :meth:`_combined_jacobian_blocks`, over the 12 coordinates of each element's node
        pair, stacked into one evaluation; only the elements whose pipe body touches (or is
        within a micrometre of) the wall are differentiated, the others' loads being zero
        around the state.  Section damping: ``f_qt`` times its exact velocity derivative
        (:meth:`SectionDamping.velocity_jacobian`) for every element; its derivative by the
        coordinates (of order ``D |w|`` against ``f_qt D``, a few per cent at 10-20 ms steps)
        is left out, which modified Newton tolerates.

        Returns
        -------
        elements : numpy.ndarray of int, shape (k,)
            Differentiated elements ``e`` (nodes ``e``, ``e+1``).
        blocks : numpy.ndarray, shape (k, 12, 12)
            Rows: the loads on node ``e`` then ``e+1``; columns: their coordinates.
        """
        empty = (np.zeros(0, dtype=int), np.zeros((0, 12, 12)))
        fq, fqt = abs(float(factor_q)), abs(float(factor_qt))
        if not self.has_coupled_loads or (fq == 0.0 and fqt == 0.0):
            return empty
        nn = self.node_count
        q = np.asarray(q, dtype=float).reshape(nn, 6)
        qt = np.asarray(qt, dtype=float).reshape(nn, 6)
        q_pair = np.concatenate([q[:-1], q[1:]], axis=1)
        qt_pair = np.concatenate([qt[:-1], qt[1:]], axis=1)
        elements = self._all_nodes[:-1]
        damping = None
        if self.section_damping is not None and fqt != 0.0:
            # linear in the velocities: exact and cheap (SectionDamping.velocity_jacobian)
            damping = float(factor_qt) * self.section_damping.velocity_jacobian(
                *self._pair_frames(q_pair, elements))
        if self.body_contact is None:
            return (elements, damping) if damping is not None else empty
        load_i, load_j, body = self._pair_rows(q_pair, qt_pair, elements, damping=False)
        active = np.flatnonzero(body.state.penetration > -_ACTIVE_GAP)
        count = active.size
        if count == 0:
            return (elements, damping) if damping is not None else empty
        steps = np.empty(12)
        for k in range(12):
            kind = (k % 6) // 3
            steps[k] = min(_EPS_Q[kind] / fq if fq else np.inf,
                           _EPS_QT[kind] / fqt if fqt else np.inf)
        stacked_q = np.empty((12, count, 12))
        stacked_q[:] = q_pair[active]
        stacked_qt = np.empty((12, count, 12))
        stacked_qt[:] = qt_pair[active]
        for k in range(12):
            stacked_q[k, :, k] += steps[k] * float(factor_q)
            stacked_qt[k, :, k] += steps[k] * float(factor_qt)
        pert_i, pert_j, _ = self._pair_rows(stacked_q.reshape(-1, 12),
                                            stacked_qt.reshape(-1, 12), np.tile(active, 12),
                                            damping=False)
        perturbed = np.concatenate([pert_i, pert_j], axis=1).reshape(12, count, 12)
        perturbed -= np.concatenate([load_i[active], load_j[active]], axis=1)
        blocks = np.transpose(perturbed, (1, 2, 0)) / steps
        if damping is None:
            return active, blocks
        damping[active] += blocks
        return elements, damping

    def _coupled_triplets(self, elements, blocks) -> np.ndarray:
        """``(row, column, -value)`` triplets of coupled Jacobian blocks, shape (144 k, 3)."""
        first = 6 * np.asarray(elements)[:, None, None]
        local = np.arange(12)
        rows = np.broadcast_to(first + local[None, :, None], blocks.shape)
        cols = np.broadcast_to(first + local[None, None, :], blocks.shape)
        return np.column_stack([rows.reshape(-1), cols.reshape(-1), -blocks.reshape(-1)])

    def _stacked_rows(self, copies: int) -> np.ndarray:
        """Node index of each row of ``copies`` stacked copies of the string (kept)."""
        cache = self.__dict__.setdefault("_stacked_rows_cache", {})
        rows = cache.get(copies)
        if rows is None or rows.size != copies * self.node_count:
            rows = cache[copies] = np.tile(np.arange(self.node_count), copies)
        return rows

    def jacobian_matrix(self, t, q, qt, factor_q, factor_qt, *,
                        base_forces=None) -> sp.csr_matrix:
        """``-(f_q df/dq + f_qt df/dqt)`` as a sparse CSR matrix (Exudyn's convention).

        ``base_forces``: :meth:`generalized_force` at the same ``(t, q, qt)`` if known (the
        Exudyn callback passes the residual's forces); it must belong to this very state.
        """
        start = time.perf_counter()
        if base_forces is not None and self.has_coupled_loads:
            # the stacked differences hold the node-local loads only
            nn = self.node_count
            q6 = np.asarray(q, dtype=float).reshape(nn, 6)
            qt6 = np.asarray(qt, dtype=float).reshape(nn, 6)
            load_i, load_j, _ = self._pair_rows(np.concatenate([q6[:-1], q6[1:]], axis=1),
                                                np.concatenate([qt6[:-1], qt6[1:]], axis=1),
                                                self._all_nodes[:-1])
            base_forces = (np.asarray(base_forces, dtype=float).reshape(nn, 6)
                           - scatter_pairs(load_i, load_j))
        data = -self._combined_jacobian_blocks(t, q, qt, factor_q, factor_qt,
                                               base_forces).reshape(-1)
        size = 6 * self.node_count
        matrix = sp.csr_matrix((data, self._jac_cols, self._jac_indptr), shape=(size, size))
        elements, blocks = self._coupled_jacobian_blocks(t, q, qt, factor_q, factor_qt)
        if elements.size:
            extra = self._coupled_triplets(elements, blocks)
            matrix = matrix + sp.csr_matrix((extra[:, 2], (extra[:, 0].astype(int),
                                                           extra[:, 1].astype(int))),
                                            shape=(size, size))
        self.timers.jacobian += time.perf_counter() - start
        self.timers.jacobian_calls += 1
        return matrix

    # ------------------------------------------------------------------ Exudyn
    def add_to(self, mbs, *, initial_velocity=None) -> BeamStringSystem:
        """Add nodes, beams, the load ``GenericODE2`` and the supports to ``mbs``.

        Parameters
        ----------
        mbs : exudyn.MainSystem
        initial_velocity : array_like, optional
            Initial coordinates' velocities, shape (6 (n+1),) (translations global, angular
            velocities in the node frames).

        Returns
        -------
        BeamStringSystem
        """
        return BeamStringSystem(self, mbs, initial_velocity)


def _rows_of(values, rows):
    """``values[rows]`` for a slice or an index array (``np.take`` gathers rows of 2-D arrays
    several times faster than fancy indexing)."""
    if isinstance(rows, slice):
        return values[rows]
    return np.take(values, rows, axis=0)


def _lump(element_values):
    values = np.asarray(element_values, dtype=float)
    out = np.zeros(values.size + 1)
    out[:-1] += 0.5 * values
    out[1:] += 0.5 * values
    return out


# ------------------------------------------------------------------------------ outputs
@dataclass(frozen=True)
class BeamProfiles:
    """Profiles of the beam string at one instant (SI), for a Results object.

    Node arrays (length n+1): ``node_md``, ``lateral_displacement`` (distance from the hole
    axis [m]), ``lateral_angle`` (direction around the hole from the low side [rad]),
    ``side_force`` (wall normal force at the node contact -- the tool joint or stabiliser
    [N]), ``side_force_per_length`` (the wall load per length of string: the node's force plus
    half the mid-span forces of its two elements, over its tributary length [N/m]),
    ``friction_axial`` [N], ``friction_tangential`` [N], ``penetration`` [m],
    ``contact_state`` (1 in contact, 0 free), ``axial_displacement`` [m] (along the path,
    positive downhole), ``rotation_rate`` [rad/s].
    Element arrays (length n): ``element_md``, ``tension`` (axial force [N]), ``torque`` [N m],
    ``bending_moment`` (magnitude [N m]), ``shear_force`` (magnitude [N]), ``curvature``
    (magnitude [1/m]) at the element mid-points; the pipe-body contact at the mid-points
    (:mod:`exudrill.body_contact`, zeros without it): ``body_side_force`` [N],
    ``body_friction_axial``, ``body_friction_tangential`` [N], ``body_penetration`` [m] and
    ``body_contact_state`` (1 in contact).
    """

    node_md: np.ndarray
    lateral_displacement: np.ndarray
    lateral_angle: np.ndarray
    side_force: np.ndarray
    side_force_per_length: np.ndarray
    friction_axial: np.ndarray
    friction_tangential: np.ndarray
    penetration: np.ndarray
    contact_state: np.ndarray
    axial_displacement: np.ndarray
    rotation_rate: np.ndarray
    element_md: np.ndarray
    tension: np.ndarray
    torque: np.ndarray
    bending_moment: np.ndarray
    shear_force: np.ndarray
    curvature: np.ndarray
    node_position: np.ndarray
    body_side_force: np.ndarray
    body_friction_axial: np.ndarray
    body_friction_tangential: np.ndarray
    body_penetration: np.ndarray
    body_contact_state: np.ndarray

    @property
    def total_side_force(self) -> float:
        """Sum of all wall forces, node and pipe-body contacts [N]."""
        return float(np.sum(self.side_force) + np.sum(self.body_side_force))

    def as_dict(self) -> dict:
        """The arrays by name (for a Results container)."""
        return {name: getattr(self, name) for name in self.__dataclass_fields__}


@dataclass(frozen=True)
class BeamSensors:
    """Scalar readings at one instant (SI, sign conventions of docs/conventions.md)."""

    time: float
    hook_load: float
    surface_torque: float
    surface_speed: float
    bit_speed: float
    wob: float
    tob: float
    bit_lateral: np.ndarray


class BeamStringSystem:
    """A :class:`BeamStringModel` added to an Exudyn system: item numbers, readers, hooks.

    Build it with :meth:`BeamStringModel.add_to`.  :meth:`post_step` must run after every
    accepted step (it is installed as the post-step function unless ``install_hooks=False`` in
    :meth:`solve_dynamic`): it wraps the rotation vectors and advances the hole bottom.
    """

    def __init__(self, model: BeamStringModel, mbs, initial_velocity=None):
        self.model = model
        self.mbs = mbs
        nn = model.node_count
        q0 = model.initial_coordinates().reshape(nn, 6)
        qt0 = (np.zeros((nn, 6)) if initial_velocity is None
               else np.asarray(initial_velocity, float).reshape(nn, 6))
        self.nodes = []
        for i in range(nn):
            reference = list(model.reference_position[i]) + list(model.reference_rotation[i])
            self.nodes.append(mbs.AddNode(NodeRigidBodyRotVecLG(
                referenceCoordinates=reference, initialCoordinates=list(q0[i]),
                initialVelocities=list(qt0[i]))))
        self.elements = []
        for e in range(model.geometry.element_count):
            section = exu.BeamSection()
            stiffness = np.diag(model.stiffness[e])
            section.stiffnessMatrix = stiffness
            # exudyn 1.13.6 ignores it; with the model's own section damping it stays zero
            # so that a later Exudyn that honours it would not damp twice
            section.dampingMatrix = (np.zeros((6, 6)) if model.section_damping is not None
                                     else np.diag(model.beta * model.stiffness[e]))
            section.massPerLength = float(model.geometry.linear_mass[e])
            section.inertia = np.diag(model.inertia[e])
            self.elements.append(mbs.AddObject(ObjectBeamGeometricallyExact(
                nodeNumbers=[self.nodes[e], self.nodes[e + 1]],
                length=float(model.element_length[e]), sectionData=section)))
        size = 6 * nn
        mass = sp.lil_matrix((size, size))
        if model.top_has_drive:
            if model.top_drive.inertia > 0.0 and model.top_rotation in ("speed", "torque"):
                mass[3, 3] = model.top_drive.inertia
            if model.has_block and model.drawworks.block_mass > 0.0:
                for k in range(3):
                    mass[k, k] = model.drawworks.block_mass
        self._mass = exu.MatrixContainer()
        self._mass.SetWithSparseMatrix(mass.tocsr(), size, size)
        self._jacobian = exu.MatrixContainer()

        # Newton evaluates the Jacobian right after the residual at the same state: the
        # last force call is kept (Exudyn's argument lists and the result) so that the
        # Jacobian's differences reuse it instead of evaluating the state again.  The model's
        # set-points change only in the step hooks, outside Newton.
        last = [None]
        # (row, column, value) of the block-diagonal Jacobian; Exudyn copies it out, so one
        # array is refilled (a scipy matrix per call cost ~0.2 ms of checks at 300 elements)
        rows = np.repeat(np.arange(size), 6)
        triplets = np.column_stack([rows, model._jac_cols, np.zeros(rows.size)]).astype(float)
        # with section damping every element has a coupled block: a fixed pattern, so one
        # array holds both (vstack and the triplet indices cost ~1.5 ms per call at 300 el.)
        all_elements = model._all_nodes[:-1]
        combined = None
        if model.section_damping is not None:
            pattern = model._coupled_triplets(all_elements, np.zeros((nn - 1, 12, 12)))
            combined = np.vstack([triplets, pattern])
            coupled_values = combined[triplets.shape[0]:, 2].reshape(nn - 1, 12, 12)

        def force(mbs_, t, item, q, q_t):
            out = model.generalized_force(t, q, q_t)
            # the Jacobian's stacked rows hold the node-local loads only
            local = (out if not model.has_coupled_loads
                     else out - model.last_coupled_loads.reshape(-1))
            last[0] = (t, q, q_t, local)
            # Exudyn reads the result as a sequence: a memoryview yields plain floats, a numpy
            # array numpy scalars (measured in string/lumped.py: ~7x slower)
            return memoryview(out)

        def jacobian(mbs_, t, item, q, q_t, f_q, f_qt):
            start = time.perf_counter()
            cached = last[0]
            base = (cached[3] if cached is not None and cached[0] == t and cached[1] == q
                    and cached[2] == q_t else None)
            blocks = model._combined_jacobian_blocks(t, q, q_t, f_q, f_qt, base)
            elements, pair_blocks = model._coupled_jacobian_blocks(t, q, q_t, f_q, f_qt)
            # Exudyn sums repeated triplets; the element blocks lie inside the beams' own
            # pattern, so the sparsity of the system matrix does not change
            if combined is not None and elements.size == nn - 1:
                np.negative(blocks.reshape(-1), out=combined[:triplets.shape[0], 2])
                np.negative(pair_blocks, out=coupled_values)
                values = combined
            else:
                np.negative(blocks.reshape(-1), out=triplets[:, 2])
                values = (triplets if not elements.size else
                          np.vstack([triplets,
                                     model._coupled_triplets(elements, pair_blocks)]))
            self._jacobian.SetWithSparseMatrix(values, size, size, useDenseMatrix=False)
            model.timers.jacobian += time.perf_counter() - start
            model.timers.jacobian_calls += 1
            return self._jacobian

        self._user_functions = (force, jacobian)  # kept for checks of the callback path
        self.loads = mbs.AddObject(ObjectGenericODE2(
            nodeNumbers=self.nodes, massMatrix=self._mass, forceUserFunction=force,
            jacobianUserFunction=jacobian))
        self.ground = mbs.AddObject(ObjectGround())
        self.joints = {}
        if model.supports is None:
            axes = [0 if model.top_axial != "fixed" else 1, 1, 1,
                    1 if model.top_rotation == "fixed" else 0, 1, 1]
            self.joints[0] = self._joint(0, axes)
        else:
            for support in model.supports:
                node = support.node % nn
                axes = [int(bool(a)) for a in support.translation] + [
                    int(bool(a)) for a in support.rotation]
                if any(axes):
                    self.joints[node] = self._joint(node, axes)
        self._last_time = 0.0
        self.speed_schedule = None
        self.hook_velocity_schedule = None

    def _joint(self, node, axes):
        m = self.model
        ground = self.mbs.AddMarker(MarkerBodyRigid(
            bodyNumber=self.ground, localHT=exu.HT(rotation=m.frames[node],
                                                    translation=m.position0[node])))
        marker = self.mbs.AddMarker(MarkerNodeRigid(nodeNumber=self.nodes[node]))
        return self.mbs.AddObject(GenericJoint(markerNumbers=[ground, marker],
                                               constrainedAxes=axes))

    # ------------------------------------------------------------------ state access
    def coordinates(self):
        """Current coordinates and velocities of the beam nodes, each shape (6 (n+1),)."""
        q = np.asarray(self.mbs.systemData.GetODE2Coordinates())
        qt = np.asarray(self.mbs.systemData.GetODE2Coordinates_t())
        index = self.coordinate_index()
        return q[index], qt[index]

    def coordinate_index(self) -> np.ndarray:
        """System ODE2 indices of the beam coordinates (after ``mbs.Assemble()``)."""
        if not hasattr(self, "_index"):
            start = np.array([self.mbs.GetNodeODE2Index(n) for n in self.nodes])
            self._index = (start[:, None] + np.arange(6)[None, :]).reshape(-1)
        return self._index

    def joint_reaction(self, node: int = 0):
        """Reaction of a support in the node's initial frame: force [N], moment [N m].

        For the top joint, ``force[0]`` is the pull of the string along the path (the hook
        load when ``top_axial="fixed"``) and ``-moment[0]`` the torque the top applies to the
        string (the surface torque when ``top_rotation="fixed"``).
        """
        joint = self.joints[node % self.model.node_count]
        force = np.asarray(self.mbs.GetObjectOutput(joint, exu.OutputVariableType.ForceLocal))
        moment = np.asarray(self.mbs.GetObjectOutput(joint, exu.OutputVariableType.TorqueLocal))
        return force, moment

    def element_outputs(self):
        """Section forces, moments and curvatures at the element mid-points (local frame).

        Returns
        -------
        force, moment, curvature : numpy.ndarray, shape (n, 3)
            ``(N, Q_y, Q_z)`` [N], ``(M_t, M_y, M_z)`` [N m], curvature [1/m].
        """
        get = self.mbs.GetObjectOutputBody
        ovt = exu.OutputVariableType
        force = np.array([get(e, ovt.ForceLocal, [0.0, 0.0, 0.0]) for e in self.elements])
        moment = np.array([get(e, ovt.TorqueLocal, [0.0, 0.0, 0.0]) for e in self.elements])
        curvature = np.array([get(e, ovt.CurvatureLocal, [0.0, 0.0, 0.0])
                              for e in self.elements])
        return force, moment, curvature

    def profiles(self) -> BeamProfiles:
        """Profiles of the current state (see :class:`BeamProfiles`)."""
        m = self.model
        q, qt = self.coordinates()
        x, rot = m.configuration(q)
        qt6 = qt.reshape(-1, 6)
        contact = m.contact_state(q, qt)
        nn = m.node_count
        if contact is None:
            md = m.geometry.node_md + np.einsum("ij,ij->i", x - m.position0, m.tangent0)
            offset, distance = radial_offset(x, m.position0, m.tangent0)
            tangent = m.tangent0
            zeros = np.zeros(nn)
            normal_force = friction_a = friction_t = penetration = zeros
        else:
            md, offset, distance = contact.md, contact.offset, contact.distance
            tangent = contact.tangent
            normal_force = contact.normal_force
            friction_a, friction_t = contact.friction_axial, contact.friction_tangential
            penetration = contact.penetration
        force, moment, curvature = self.element_outputs()
        body = m.body_contact_state(q, qt)
        ne = nn - 1
        if body is None:
            body_normal = body_a = body_t = np.zeros(ne)
            body_penetration = np.full(ne, -np.inf)
        else:
            body_normal = body.state.normal_force
            body_a = body.state.friction_axial
            body_t = body.state.friction_tangential
            body_penetration = body.state.penetration
        wall_load = normal_force + scatter_pairs(0.5 * body_normal[:, None],
                                                 0.5 * body_normal[:, None])[:, 0]
        return BeamProfiles(
            node_md=m.geometry.node_md.copy(),
            lateral_displacement=distance,
            lateral_angle=high_side_angle(offset, tangent),
            side_force=normal_force,
            side_force_per_length=wall_load / m.tributary,
            friction_axial=friction_a,
            friction_tangential=friction_t,
            penetration=penetration,
            contact_state=(normal_force > 0.0).astype(int),
            axial_displacement=md - m.geometry.node_md,
            rotation_rate=qt6[:, 3].copy(),
            element_md=m.geometry.element_md,
            tension=force[:, 0],
            torque=moment[:, 0],
            bending_moment=np.hypot(moment[:, 1], moment[:, 2]),
            shear_force=np.hypot(force[:, 1], force[:, 2]),
            curvature=np.linalg.norm(curvature[:, 1:], axis=1),
            node_position=x,
            body_side_force=body_normal,
            body_friction_axial=body_a,
            body_friction_tangential=body_t,
            body_penetration=body_penetration,
            body_contact_state=(body_normal > 0.0).astype(int),
        )

    def sensors(self, t=None) -> BeamSensors:
        """Hook load, surface torque and speeds, WOB/TOB and the bit's lateral offset."""
        m = self.model
        t = self.mbs.systemData.GetTime() if t is None else t
        q, qt = self.coordinates()
        qt6 = qt.reshape(-1, 6)
        if m.top_has_drive and m.top_axial == "block":
            hook = m.drawworks.hook_load(m.line_force(t, q, qt), m.gravity)
        elif 0 in self.joints and m.top_axial == "fixed":
            hook = float(self.joint_reaction(0)[0][0])
        else:
            hook = 0.0
        if m.top_has_drive and m.top_rotation in ("speed", "torque"):
            torque = m.drive_torque(t, q, qt)
        elif 0 in self.joints and m.top_rotation == "fixed":
            torque = -float(self.joint_reaction(0)[1][0])
        else:
            torque = 0.0
        wob = tob = 0.0
        if np.isfinite(m.state.bottom_md):
            pen, rate = m.bit_penetration(q, qt)
            wob = float(m.bottom_contact.force(pen, rate)[0])
            tob = -float(m.bit_law.evaluate(wob, qt6[-1, 3]).torque)
        wob += m.bit_force * m.load_factor(t)
        tob += m.bit_torque * m.load_factor(t)
        x, _ = m.configuration(q)
        offset, _ = radial_offset(x[-1:], m.position0[-1:], m.tangent0[-1:])
        return BeamSensors(time=float(t), hook_load=float(hook), surface_torque=float(torque),
                           surface_speed=float(qt6[0, 3]), bit_speed=float(qt6[-1, 3]),
                           wob=wob, tob=tob, bit_lateral=offset[0])

    # ------------------------------------------------------------------ hooks
    def pre_step(self, mbs, t):
        """Advance the set-points to the step ending at ``t`` (speed and hook schedules)."""
        s = self.model.state
        start = self._last_time
        s.theta_setpoint += s.speed_setpoint * (start - s.reference_time)
        s.hook_position += s.hook_velocity * (start - s.reference_time)
        s.reference_time = start
        if self.speed_schedule is not None:
            s.speed_setpoint = 0.5 * (self.speed_schedule(start) + self.speed_schedule(t))
        if self.hook_velocity_schedule is not None:
            s.hook_velocity = 0.5 * (self.hook_velocity_schedule(start)
                                     + self.hook_velocity_schedule(t))
        return True

    def wrap_rotations(self, mbs) -> int:
        """Re-parametrise node rotation vectors beyond pi to ``|theta| <= pi``.

        Both the current and the start-of-step configurations are rewritten (the Lie-group
        integrator composes from the latter).  Returns the number of wrapped nodes.
        """
        m = self.model
        index = self.coordinate_index().reshape(-1, 6)[:, 3:].reshape(-1)
        wrapped = 0
        for configuration in (exu.ConfigurationType.Current, exu.ConfigurationType.StartOfStep):
            q = np.asarray(mbs.systemData.GetODE2Coordinates(configuration=configuration))
            theta = q[index].reshape(-1, 3) + m.reference_rotation
            big = np.einsum("ij,ij->i", theta, theta) > np.pi * np.pi
            if np.any(big):
                q = q.copy()
                q[index] = (wrap_rotation_vectors(theta) - m.reference_rotation).reshape(-1)
                mbs.systemData.SetODE2Coordinates(q, configuration=configuration)
                wrapped = max(wrapped, int(np.sum(big)))
        return wrapped

    def post_step(self, mbs, t):
        """Wrap the rotation vectors to ``|theta| <= pi``; advance the bottom by ROP dt."""
        m = self.model
        self.wrap_rotations(mbs)
        s = m.state
        if np.isfinite(s.bottom_md):
            qc, qtc = self.coordinates()
            pen, rate = m.bit_penetration(qc, qtc)
            wob = float(m.bottom_contact.force(pen, rate)[0])
            s.rop = float(m.bit_law.evaluate(wob, qtc.reshape(-1, 6)[-1, 3]).rop)
            s.bottom_md += s.rop * (t - self._last_time)
        self._last_time = t
        return True


# ------------------------------------------------------------------------------ solvers
def dynamic_settings(end_time: float, step: float = 0.02, *, spectral_radius: float = 0.6,
                     tolerance: float = 1e-3, absolute_tolerance: float = 10.0,
                     modified_newton: bool = True, jacobian_every_step: bool = True):
    """Exudyn generalized-alpha settings for the beam string.

    The defaults are the fastest measured policy at equal accuracy (docs/beam_string.md
    "Speed"): one fresh Jacobian per step and a tolerance that a single Newton step with it
    mostly meets.  With a Jacobian kept over steps (the classic modified Newton) the rotating
    string needed 3-4.5 iterations per step and a new Jacobian in about every second step
    anyway, since the frames of the spinning nodes and the friction slopes change within one
    step; after a fresh Jacobian one iteration lowers the residual by ~1e-3 (to ~1 N at 300
    elements).  A looser relative tolerance (1e-2) saved another ~0.2 iterations per step at
    20 ms but let a 40 ms run diverge.

    Parameters
    ----------
    end_time, step : float
        [s]; 20 ms: 300 elements faster than real time with a bit-speed error of ~0.15 rpm
        (10 ms: ~0.05 rpm) in the benchmark's stick-slip.
    spectral_radius : float
        ``rho_inf`` of generalized-alpha; <= 0.6 for a rotating string (module docstring).
    tolerance, absolute_tolerance : float
        Newton tolerances: residual relative to the step's initial residual [-] and the
        residual's 2-norm over all coordinates [N, N m] (either suffices).  Statics and checks
        that need tight equilibrium pass their own (``solve_static``: 1e-8 and 1e-2 N).
    modified_newton : bool
        Reuse the Jacobian over the iterations of a step (and, with ``jacobian_every_step``
        False, over steps until the convergence rate drops); False: full Newton.
    jacobian_every_step : bool
        With ``modified_newton``: a new Jacobian at the start of every step
        (``newton.modifiedNewtonJacUpdatePerStep``).
    """
    if not (end_time > 0.0 and step > 0.0):
        raise ConfigError("end_time and step must be > 0 s", key="solver")
    ss = exu.SimulationSettings()
    ss.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    # the sparsity pattern of beams, load blocks and joints never changes: analyse it once
    ss.linearSolver.reuseAnalyzedPattern = True
    ti = ss.timeIntegration
    ti.endTime = float(end_time)
    ti.numberOfSteps = max(1, int(round(end_time / step)))
    ti.generalizedAlpha.spectralRadius = float(spectral_radius)
    ti.newton.relativeTolerance = tolerance
    ti.newton.absoluteTolerance = absolute_tolerance
    ti.newton.useModifiedNewton = bool(modified_newton)
    ti.newton.modifiedNewtonJacUpdatePerStep = bool(modified_newton and jacobian_every_step)
    ti.verboseMode = 0
    ti.adaptiveStep = True
    ss.solution.file.write = False
    return ss


def linear_modes(system: BeamStringSystem, clamped_nodes=(0,), count: int | None = None):
    """Undamped natural frequencies and mode shapes of the string about its initial state.

    The mass matrix and the tangent stiffness (the Jacobian of the ODE2 right-hand side,
    including the load ``GenericODE2``) come from Exudyn's static solver; the coordinates of
    ``clamped_nodes`` are removed and the generalized eigenproblem ``K phi = omega^2 M phi``
    is solved densely (scipy ``eigh``).  Rotation coordinates are rotation vectors, so the
    mass and stiffness are consistent only for small node rotations (build the string so that
    its node frames are near the identity, e.g. along x with ``first_normal=(0, 1, 0)``).

    Parameters
    ----------
    system : BeamStringSystem
        Assembled; supports given as joints must be absent (use ``supports=[]``).
    clamped_nodes : sequence of int
        Nodes whose six coordinates are fixed.
    count : int, optional
        Number of lowest modes returned.

    Returns
    -------
    frequencies : numpy.ndarray
        [Hz], ascending.
    shapes : numpy.ndarray, shape (n+1, 6, modes)
        Node coordinate amplitudes (zero at the clamped nodes).
    """
    from scipy.linalg import eigh

    if system.joints:
        raise ModelError("linear_modes needs a string without joint supports (supports=[])")
    solver = exu.MainSolverStatic()
    settings = exu.SimulationSettings()
    settings.solution.file.write = False
    settings.staticSolver.verboseMode = 0
    solver.InitializeSolver(system.mbs, settings)
    solver.ComputeMassMatrix(system.mbs)
    mass = np.asarray(solver.GetSystemMassMatrix())
    solver.ComputeJacobianODE2RHS(system.mbs, scalarFactor_ODE2=-1.0, scalarFactor_ODE2_t=0.0,
                                  scalarFactor_ODE1=0.0)
    size = solver.GetODE2size()
    stiffness = np.asarray(solver.GetSystemJacobian())[:size, :size]
    solver.FinalizeSolver(system.mbs, settings)
    index = system.coordinate_index().reshape(-1, 6)
    fixed = index[[node % system.model.node_count for node in clamped_nodes]].reshape(-1)
    free = np.setdiff1d(np.arange(size), fixed)
    values, vectors = eigh(stiffness[np.ix_(free, free)], mass[np.ix_(free, free)])
    order = np.argsort(np.abs(values))
    if count is not None:
        order = order[:count]
    frequencies = np.sqrt(np.abs(values[order])) / (2.0 * np.pi)
    full = np.zeros((size, order.size))
    full[free] = vectors[:, order]
    shapes = full[index.reshape(-1)].reshape(system.model.node_count, 6, order.size)
    return frequencies, shapes


def initial_residual(system: BeamStringSystem) -> np.ndarray:
    """Exudyn's ODE2 right-hand side of the beam nodes in the initial state, shape (n+1, 6).

    For a string bent to the well path from its straight reference these are the forces and
    moments that hold it there (apart from the loads at time 0).
    """
    solver = exu.MainSolverStatic()
    settings = exu.SimulationSettings()
    settings.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    settings.solution.file.write = False
    settings.staticSolver.verboseMode = 0
    solver.InitializeSolver(system.mbs, settings)
    solver.ComputeODE2RHS(system.mbs)
    residual = np.asarray(solver.GetSystemResidual())
    return residual[system.coordinate_index()].reshape(-1, 6)


def solve_static(system: BeamStringSystem, *, pseudo_time: float = 1.0e4, steps: int = 20,
                 ramp_fraction: float = 0.5, ramp: bool = True, release: bool = True,
                 displacement_tolerance: float = 1e-5, settings=None) -> int:
    """Static equilibrium by quasi-static implicit integration (pseudo-transient continuation).

    Exudyn's ``SolveStatic`` does not converge for these beams once the node rotations exceed
    ~1.5 rad (measured with exudyn 1.13.6: a straight cantilever whose nodes are turned by
    pi/2 about their own axis needs thousands of load steps of 25 iterations; at 0.1 / 0.3 / 1
    rad it needs 7 / 9 / 21 iterations), and a string along a curved well has rotations of
    the order of the well's total direction change.  The static state is therefore found as
    the limit of an implicit generalized-alpha integration with steps so long that inertia is
    negligible (``M / (beta dt^2) << K``) and maximal numerical dissipation (rho_inf = 0),
    which keeps the Lie-group rotation update: pseudo-transient continuation (Kelley & Keyes
    1998, SIAM J. Numer. Anal. 35(2), 508-523).  The loads ramp over ``ramp_fraction`` of the
    pseudo time and are then held; the state must stop moving.

    Parameters
    ----------
    system : BeamStringSystem
        Assembled system; its current initial state is the start.
    pseudo_time : float
        Length of the pseudo-transient [s].
    steps : int
        Number of steps (``dt = pseudo_time / steps``).
    ramp_fraction : float
        Share of the pseudo time over which the loads grow [-].
    ramp : bool
        Ramp the loads from zero (a new solve) or hold them (continuation from a previous
        equilibrium after a load change).
    release : bool
        With ``ramp``: start from exact equilibrium by adding the loads that hold the initial
        (bent) configuration (:func:`initial_residual`) and release them while the other
        loads ramp in, a homotopy that lets the bent string settle gradually into the wall.
    displacement_tolerance : float
        Largest coordinate change over the last step that counts as converged [m, rad].
    settings : exudyn.SimulationSettings, optional
        Replaces the default integration settings.

    Returns
    -------
    int
        Number of force-function calls (a cost measure).

    Raises
    ------
    SolverError
        If the integration fails or the state still moves at the end.
    """
    model = system.model
    mbs = system.mbs
    if not (pseudo_time > 0.0 and steps >= 2 and 0.0 < ramp_fraction < 1.0):
        raise ConfigError("pseudo_time > 0, steps >= 2 and 0 < ramp_fraction < 1 required",
                          key="solve_static")
    saved_ramp = model.ramp_time
    model.ramp_time = ramp_fraction * pseudo_time if ramp else 0.0
    model.holding_loads[:] = 0.0
    if ramp and release:
        model.holding_loads[:] = -initial_residual(system)
    index = system.coordinate_index()
    history = []

    def post(mbs_, t):
        system.wrap_rotations(mbs_)
        history.append(np.asarray(mbs_.systemData.GetODE2Coordinates())[index].copy())
        return True

    mbs.SetPreStepUserFunction(lambda mbs_, t: True)
    mbs.SetPostStepUserFunction(post)
    if settings is None:
        settings = dynamic_settings(pseudo_time, pseudo_time / steps, spectral_radius=0.0,
                                    modified_newton=False, tolerance=1e-8,
                                    absolute_tolerance=1e-2)
        settings.timeIntegration.generalizedAlpha.computeInitialAccelerations = False
        # fail within seconds instead of creeping on with ever smaller steps (measured: a
        # failing solve went on for minutes at steps of 1e-7 s of pseudo time)
        settings.timeIntegration.minimumStepSize = 1e-6 * pseudo_time / steps
    calls = model.timers.force_calls
    try:
        ok = mbs.SolveDynamic(settings)
    except Exception as exc:
        raise SolverError(f"static beam-string solve failed: {exc}") from None
    finally:
        model.ramp_time = saved_ramp
        model.holding_loads[:] = 0.0
    if not ok or len(history) < 2:
        raise SolverError("static beam-string solve failed")
    last, previous = history[-1].reshape(-1, 6), history[-2].reshape(-1, 6)
    turn = np.einsum("nji,njk->nik", rotation_matrices(previous[:, 3:] + model.reference_rotation),
                     rotation_matrices(last[:, 3:] + model.reference_rotation))
    change = float(max(np.max(np.abs(last[:, :3] - previous[:, :3])),
                       np.max(np.linalg.norm(rotation_vectors(turn), axis=1))))
    if not np.isfinite(change) or change > displacement_tolerance:
        raise SolverError(f"static beam-string solve did not settle: the state still moved by "
                          f"{change:.3g} over the last pseudo step (tolerance "
                          f"{displacement_tolerance:.3g}); use more steps or a longer "
                          f"pseudo time")
    q = np.asarray(mbs.systemData.GetODE2Coordinates())
    mbs.systemData.SetODE2Coordinates(q, configuration=exu.ConfigurationType.Initial)
    zero = np.zeros_like(q)
    mbs.systemData.SetODE2Coordinates_t(zero, configuration=exu.ConfigurationType.Initial)
    mbs.systemData.SetODE2Coordinates_t(zero, configuration=exu.ConfigurationType.Current)
    return model.timers.force_calls - calls


@dataclass
class DynamicRun:
    """Recorded time series of :func:`run_dynamic` (SI) and the cost split.

    ``time`` [s]; ``hook_load`` [N]; ``surface_torque`` [N m]; ``surface_speed``,
    ``bit_speed`` [rad/s]; ``wob`` [N]; ``tob`` [N m]; ``bit_lateral`` (n_t, 3) [m];
    ``wall_time`` [s] of ``SolveDynamic``; ``force_time``, ``jacobian_time`` [s] in the user
    functions and their call counts.
    """

    time: list = field(default_factory=list)
    hook_load: list = field(default_factory=list)
    surface_torque: list = field(default_factory=list)
    surface_speed: list = field(default_factory=list)
    bit_speed: list = field(default_factory=list)
    wob: list = field(default_factory=list)
    tob: list = field(default_factory=list)
    bit_lateral: list = field(default_factory=list)
    wall_time: float = 0.0
    force_time: float = 0.0
    jacobian_time: float = 0.0
    force_calls: int = 0
    jacobian_calls: int = 0

    def arrays(self) -> dict:
        return {name: np.asarray(getattr(self, name)) for name in
                ("time", "hook_load", "surface_torque", "surface_speed", "bit_speed", "wob",
                 "tob", "bit_lateral")}


def run_dynamic(system: BeamStringSystem, end_time: float, step: float = 0.02, *,
                speed_schedule=None, hook_velocity_schedule=None, record_every: int = 1,
                settings=None, **options) -> DynamicRun:
    """Integrate the beam string with generalized-alpha and record the sensors.

    Parameters
    ----------
    system : BeamStringSystem
        Assembled (``mbs.Assemble()`` is called if needed).
    end_time, step : float
        [s].
    speed_schedule, hook_velocity_schedule : callable, optional
        ``f(t)`` top-drive speed set-point [rad/s] and block velocity [m/s] (positive down).
    record_every : int
        Record the sensors every k-th step.
    settings : exudyn.SimulationSettings, optional
        Default :func:`dynamic_settings` (``**options`` passed on).

    Returns
    -------
    DynamicRun

    Raises
    ------
    SolverError
        If the integration fails or the state becomes non-finite (time and node named).
    """
    mbs = system.mbs
    model = system.model
    system.speed_schedule = speed_schedule
    system.hook_velocity_schedule = hook_velocity_schedule
    system._last_time = 0.0
    if speed_schedule is not None:
        model.state.speed_setpoint = float(speed_schedule(0.0))
    run = DynamicRun()
    counter = [0]

    def post(mbs_, t):
        system.post_step(mbs_, t)
        counter[0] += 1
        if counter[0] % record_every == 0:
            q, _ = system.coordinates()
            if not np.all(np.isfinite(q)):
                bad = int(np.argmax(~np.isfinite(q.reshape(-1, 6)).any(axis=1)))
                raise SolverError(f"beam string state not finite at t = {t:.4f} s, node {bad}")
            s = system.sensors(t)
            run.time.append(s.time)
            run.hook_load.append(s.hook_load)
            run.surface_torque.append(s.surface_torque)
            run.surface_speed.append(s.surface_speed)
            run.bit_speed.append(s.bit_speed)
            run.wob.append(s.wob)
            run.tob.append(s.tob)
            run.bit_lateral.append(s.bit_lateral)
        return True

    mbs.SetPreStepUserFunction(system.pre_step)
    mbs.SetPostStepUserFunction(post)
    settings = settings if settings is not None else dynamic_settings(end_time, step, **options)
    timers = model.timers
    before = (timers.force, timers.jacobian, timers.force_calls, timers.jacobian_calls)
    start = time.perf_counter()
    try:
        ok = mbs.SolveDynamic(settings)
    except SolverError:
        raise
    except Exception as exc:
        raise SolverError(f"dynamic beam-string solve failed near t = "
                          f"{system._last_time:.4f} s: {exc}") from None
    run.wall_time = time.perf_counter() - start
    if not ok:
        raise SolverError(f"dynamic beam-string solve failed near t = {system._last_time:.4f} s")
    run.force_time = timers.force - before[0]
    run.jacobian_time = timers.jacobian - before[1]
    run.force_calls = timers.force_calls - before[2]
    run.jacobian_calls = timers.jacobian_calls - before[3]
    return run


def build(model: BeamStringModel, *, initial_velocity=None):
    """A new Exudyn system with the model added and assembled.

    Returns
    -------
    (exudyn.SystemContainer, BeamStringSystem)
    """
    container = exu.SystemContainer()
    mbs = container.AddSystem()
    system = model.add_to(mbs, initial_velocity=initial_velocity)
    mbs.Assemble()
    return container, system

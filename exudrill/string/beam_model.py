"""The 3-D beam string behind the string-model run protocol (``string_model="beam"``).

:class:`BeamSimulationModel` wraps :class:`exudrill.string.beam.BeamStringModel` so that
:class:`exudrill.simulation.Simulation` -- and with it scenarios, the hydraulics coupling, the
results, the studies and the model checks -- runs the beam string exactly as it runs the lumped
one (docs/contracts.md, "String-model run protocol").  It adds no physics of its own:

* the beam, its wall contact and friction ellipse, the top drive (saturated PI with
  anti-windup, :class:`exudrill.surface.SpeedController`), the drill line and the bit-rock
  contact are those of :mod:`exudrill.string.beam`, built from the same option objects as the
  lumped string (:class:`~exudrill.surface.TopDrive`, :class:`~exudrill.surface.Drawworks`,
  the bit laws, :class:`~exudrill.bit.BottomContact`);
* the initial state is the stiff-string static equilibrium of the first set-points
  (:func:`exudrill.string.beam.solve_static`, pseudo-transient continuation) with the friction
  direction of the steady motion (trip speed and rotary speed), solved on a private Exudyn
  system; the run then starts from it with every node moving at that speed;
* the lumped string's damping options map onto the beam's (:class:`BeamDamping`), and the
  beam-only parameters (bending damping, lateral fluid drag, wall stiffness, mass
  imbalances, reference choice) come from ``SimulationOptions.string_options``.

Coordinates are the beam nodes' ``(x, y, z, theta_1, theta_2, theta_3)`` (global position,
rotation vector), 6 per node; the outputs convert them to the lumped model's quantities along
the path (axial displacement and velocity, rotary speed about the pipe axis) and add lateral
displacement, bending moment and contact state.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import exudyn as exu
import numpy as np
from exudyn.itemInterface import MarkerNodeRigid

from ..bit import BottomContact
from ..body_contact import PipeBodyContact, body_wall, scatter_pairs
from ..contact import (
    WallContact,
    axis_angle,
    default_wall,
    rotation_matrices,
    rotation_vectors,
    unwrap_near,
)
from ..errors import ConfigError, ModelError
from ..stiff_string import low_side_offset
from ..surface import Drawworks, TopDrive
from .beam import (
    BeamDamping,
    BeamStringModel,
    Imbalance,
    dynamic_settings,
    solve_static,
    straight_reference,
)
from .geometry import StringGeometry
from .lumped import GRAVITY, FluidField, Sensors, StringDamping

#: Largest generalized-alpha spectral radius for a rotating beam string (docs/beam_string.md:
#: at 0.9 a spinning beam blows up within 1-3 s at 5-10 ms steps).
MAX_SPECTRAL_RADIUS = 0.6

#: Longest element [m] the static start is known to handle (docs/beam_string.md: on the 3-D
#: friction-test well 30 m elements solved in every case tried; 60 m solved with the bit 10 m
#: off bottom and failed with it 5 m off bottom; 90 m and 100 m failed).
MAX_ELEMENT_LENGTH = 30.0

#: Beam-only parameters accepted in ``SimulationOptions.string_options``.
STRING_OPTIONS = ("bending_ratio", "bending_frequency", "fluid_lateral", "wall_stiffness",
                  "wall_damping", "body_contact", "section_damping", "imbalances", "reference",
                  "static_steps")


@dataclass(frozen=True)
class BeamProfileSet:
    """Node profiles of the beam string at one instant (SI, length n+1).

    The first five are the lumped model's (:class:`exudrill.string.lumped.Profiles`):
    ``tension`` [N] and ``torque`` [N m] (element mid-point values averaged to the nodes),
    ``axial_velocity`` [m/s] along the path, ``rotation_rate`` [rad/s] about the pipe axis and
    ``contact_force`` (wall normal force: the node contact plus half the pipe-body contacts
    of the adjacent elements, the statically equivalent node load) [N]; then
    ``lateral_displacement`` (distance of the pipe axis from the hole axis) [m],
    ``bending_moment`` [N m] and ``contact_state`` (1 where the node or the pipe body next
    to it touches, 0 free).
    """

    tension: np.ndarray
    torque: np.ndarray
    axial_velocity: np.ndarray
    rotation_rate: np.ndarray
    contact_force: np.ndarray
    lateral_displacement: np.ndarray
    bending_moment: np.ndarray
    contact_state: np.ndarray


def _element_mean(node_values):
    """Mean of the two nodes of each element."""
    v = np.asarray(node_values, dtype=float)
    return 0.5 * (v[:-1] + v[1:])


def _to_nodes(element_values, bit_value=None):
    """Element mid-point values to nodes: ends take their element (or the mean with the bit
    boundary value), interior nodes the mean of their two elements (as the lumped string).
    Rows of vectors, shape (n, k), give (n+1, k)."""
    e = np.asarray(element_values, dtype=float)
    out = np.empty((e.shape[0] + 1,) + e.shape[1:])
    out[0] = e[0]
    out[1:-1] = 0.5 * (e[:-1] + e[1:])
    out[-1] = e[-1] if bit_value is None else 0.5 * (e[-1] + bit_value)
    return out


class BeamSimulationModel:
    """The beam string with the constructor and methods of the string-model protocol.

    Parameters
    ----------
    geometry : StringGeometry
    friction_law : object, optional
        Wall-friction law (default the friction ellipse of :mod:`exudrill.friction`).
    mu_axial, mu_rotational : array_like, optional
        Static friction factors per node [-]; default the hole sections'.
    viscous_friction : array_like, optional
        Not supported by the beam's contact (the friction-temperature table); must be None.
    top_drive : TopDrive, optional
    drawworks : Drawworks, optional
    bit_law : object, optional
    bottom_contact : BottomContact, optional
    hole_depth : float, optional
        Initial hole-bottom md [m]; None: off bottom.
    damping : StringDamping, optional
        Axial and torsional modal ratios and axial/torsional fluid drag, as for the lumped
        string.  The modal ratios (and ``bending_ratio``) act as section damping (default
        ``section_damping=True``; exudyn 1.13.6's beam ignores its own section damping).
    fluid : FluidField, optional
    buoyancy : {"factor"}
        The beam carries the effective tension (buoyancy-factor form) only.
    gravity : float
        [m/s^2].
    bending_ratio, bending_frequency, fluid_lateral :
        :class:`exudrill.string.beam.BeamDamping` parameters (defaults 0.02 at 1 Hz, and
        50 N s/m per m of lateral mud drag).
    wall_stiffness, wall_damping : float
        Penalty wall stiffness [N/m per m of string] and damping ratio [-] of the contact
        (:func:`exudrill.contact.default_wall`).
    body_contact : bool
        Wall contact of the pipe body at the element mid-points as well as at the nodes
        (:mod:`exudrill.body_contact`, with :func:`exudrill.body_contact.body_wall` from
        ``wall_stiffness`` and ``wall_damping``).
    section_damping : bool
        Let the modal ratios act as strain-rate section damping
        (:mod:`exudrill.string.section_damping`; axial, torsion and bending, not shear).  On
        by default, so that the ratios act as they do on the lumped string; False leaves the
        fluid drag and the integrator's numerical damping.
    imbalances : sequence of Imbalance or mappings, optional
        Mass imbalances (``node``, ``mass`` [kg], ``eccentricity`` [m], ``phase`` [rad]).
    reference : {"straight", "curved"}
        Beam reference configuration (docs/beam_string.md).
    static_steps : int
        Pseudo-time steps of the static start (:func:`solve_static`).
    """

    default_spectral_radius = MAX_SPECTRAL_RADIUS
    default_newton = "modified"
    supports_static_loads = False
    extra_profiles = ("lateral_displacement", "bending_moment", "contact_state")

    def __init__(self, geometry: StringGeometry, *, friction_law=None, mu_axial=None,
                 mu_rotational=None, viscous_friction=None, top_drive: TopDrive | None = None,
                 drawworks: Drawworks | None = None, bit_law=None,
                 bottom_contact: BottomContact | None = None, hole_depth=None,
                 damping: StringDamping | None = None, fluid: FluidField | None = None,
                 buoyancy: str = "factor", gravity: float = GRAVITY,
                 bending_ratio: float = 0.02, bending_frequency: float = 1.0,
                 fluid_lateral: float = 50.0, wall_stiffness: float = 1.0e6,
                 wall_damping: float = 0.2, body_contact: bool = False,
                 section_damping: bool = True, imbalances=(),
                 reference: str = "straight", static_steps: int = 20):
        if not isinstance(geometry, StringGeometry):
            raise ModelError("geometry must be a StringGeometry")
        if viscous_friction is not None:
            raise ConfigError("the beam string model does not support the friction "
                              "temperature table (per-node viscous friction); use the lumped "
                              "model", key="temperature_table")
        if buoyancy != "factor":
            raise ConfigError(f"the beam string model carries the effective tension only: "
                              f"buoyancy must be 'factor', got {buoyancy!r}", key="buoyancy")
        longest = float(np.max(geometry.element_length))
        if longest > MAX_ELEMENT_LENGTH + 1e-9:
            raise ConfigError(f"the beam string model needs elements of at most "
                              f"{MAX_ELEMENT_LENGTH:g} m (its static start is not reliable with "
                              f"longer ones), the mesh has {longest:g} m; set element_length",
                              key="element_length")
        if not (isinstance(static_steps, int) and static_steps >= 2):
            raise ConfigError(f"static_steps must be an integer >= 2, got {static_steps!r}",
                              key="string_options.static_steps")
        damping = damping if damping is not None else StringDamping()
        beam_damping = BeamDamping(axial_ratio=damping.axial_ratio,
                                   torsional_ratio=damping.torsional_ratio,
                                   bending_ratio=bending_ratio,
                                   bending_frequency=bending_frequency,
                                   fluid_lateral=fluid_lateral,
                                   fluid_axial=damping.fluid_axial,
                                   fluid_torsional=damping.fluid_torsional)
        wall = default_wall(geometry, stiffness_per_length=wall_stiffness,
                            damping_ratio=wall_damping)
        # without the moment of the axial friction about the circumferential direction
        # (r f_a, a bending moment; docs/beam_string.md): with it, sliding at 0.2 m/s diverged
        # within 0.2 s at 10 ms steps (mid-string nodes spun up to 1e3 rad/s), for a
        # regularisation velocity of 1e-3 and of 1e-2 m/s alike
        contact = WallContact(geometry, wall=wall, friction_law=friction_law,
                              mu_axial=mu_axial, mu_rotational=mu_rotational,
                              axial_friction_moment=False)
        if not isinstance(body_contact, bool):
            raise ConfigError(f"body_contact must be true or false, got {body_contact!r}",
                              key="string_options.body_contact")
        body = None
        if body_contact:
            # per-node factors (the protocol's) averaged to the elements
            body = PipeBodyContact(
                geometry, contact, element_length=straight_reference(geometry)[1],
                mu_axial=None if mu_axial is None else _element_mean(contact.mu_axial),
                mu_rotational=(None if mu_rotational is None
                               else _element_mean(contact.mu_rotational)),
                wall=body_wall(geometry, stiffness_per_length=wall_stiffness,
                               damping_ratio=wall_damping))
        self.geometry = geometry
        self.node_count = geometry.node_count
        self.dof_count = 6 * geometry.node_count
        self.node_md = np.asarray(geometry.node_md, dtype=float).copy()
        self.bit_md0 = float(geometry.node_md[-1])
        self.gravity = float(gravity)
        self.buoyancy = buoyancy
        self.static_steps = static_steps
        self.beam = BeamStringModel(
            geometry, contact=contact, body_contact=body if body is not None else False,
            section_damping=bool(section_damping),
            friction=True, top_axial="block", top_rotation="speed",
            top_drive=top_drive, drawworks=drawworks, bit_law=bit_law,
            bottom_contact=bottom_contact, hole_depth=hole_depth, damping=beam_damping,
            fluid=fluid, gravity=gravity, imbalances=tuple(_imbalance(i) for i in imbalances),
            reference=reference, initial_offset=low_side_offset(geometry, contact))
        self.system = None
        self._angles = None  # node rotations about their axes, unwrapped over the run [rad]

    # -------------------------------------------------------------- protocol attributes
    @property
    def state(self):
        """The drive state (set-points, windup, hole bottom, ROP) the run's hooks write."""
        return self.beam.state

    def user_function_seconds(self) -> float:
        """Wall seconds spent so far in the force and Jacobian user functions [s]."""
        timers = self.beam.timers
        return timers.force + timers.jacobian

    @property
    def fluid(self) -> FluidField:
        return self.beam.fluid

    @property
    def top_drive(self) -> TopDrive:
        return self.beam.top_drive

    @property
    def drawworks(self) -> Drawworks:
        return self.beam.drawworks

    @property
    def bottom_contact(self) -> BottomContact:
        return self.beam.bottom_contact

    @property
    def bit_law(self):
        return self.beam.bit_law

    @staticmethod
    def check_options(options):
        """Refuse run options the beam cannot honour, naming the option and its limit."""
        if options.solver != "generalized_alpha":
            raise ConfigError(f"the beam string model needs solver 'generalized_alpha' (its "
                              f"rotation-vector nodes need the Lie-group implicit integrator "
                              f"and numerical damping), got {options.solver!r}", key="solver")
        if options.spectral_radius is not None and options.spectral_radius > MAX_SPECTRAL_RADIUS:
            raise ConfigError(f"the beam string model needs spectral_radius <= "
                              f"{MAX_SPECTRAL_RADIUS} (a rotating beam string blows up with less "
                              f"numerical damping), got {options.spectral_radius}",
                              key="spectral_radius")
        if options.fixed_top:
            raise ConfigError("fixed_top is not available for the beam string model; clamp "
                              "nodes with exudrill.string.beam.Support instead", key="fixed_top")
        unknown = set(options.string_options) - set(STRING_OPTIONS)
        if unknown:
            raise ConfigError(f"unknown beam string options {', '.join(sorted(unknown))}; "
                              f"known: {', '.join(STRING_OPTIONS)}", key="string_options")

    # -------------------------------------------------------------- kinematics
    def _rows(self, q, qt=None):
        q6 = np.asarray(q, dtype=float).reshape(-1, 6)
        qt6 = None if qt is None else np.asarray(qt, dtype=float).reshape(-1, 6)
        return q6, qt6

    def axial_displacement(self, q) -> np.ndarray:
        """Displacement of every node along its initial path tangent [m], positive downhole."""
        q6, _ = self._rows(q)
        b = self.beam
        x = b.reference_position + q6[:, :3]
        return np.einsum("ij,ij->i", x - b.position0, b.tangent0)

    def bit_displacement(self, q) -> float:
        """Displacement of the bit along the path [m], positive downhole."""
        q6, _ = self._rows(q)
        b = self.beam
        x = b.reference_position[-1] + q6[-1, :3]
        return float((x - b.position0[-1]) @ b.tangent0[-1])

    def _axial_velocity(self, q6, qt6):
        rot = self.beam.configuration(q6)[1]
        return np.einsum("ij,ij->i", qt6[:, :3], rot[:, :, 0])

    def _raw_angles(self, q6):
        """Rotation of every node about its initial path tangent, in (-pi, pi] [rad]."""
        return axis_angle(self.beam.frames, self.beam.configuration(q6)[1])

    def _unwrapped_angles(self, q6):
        raw = self._raw_angles(q6)
        if self._angles is None:
            return raw
        return unwrap_near(raw, self._angles)

    def node_kinematics(self, q, qt):
        """Per node: axial displacement [m] and velocity [m/s] along the path, rotation about
        the pipe axis [rad] (unwrapped over the accepted steps) and rotation rate [rad/s]."""
        q6, qt6 = self._rows(q, qt)
        return (self.axial_displacement(q6), self._axial_velocity(q6, qt6),
                self._unwrapped_angles(q6), qt6[:, 3].copy())

    # -------------------------------------------------------------- initial state
    def equilibrium(self, axial_velocity=0.0, rotation_rate=0.0, *, wob=None,
                    external_loads=None):
        """Stiff-string equilibrium of the string moving at the given speeds.

        1. The lateral and axial equilibrium is solved on a private Exudyn system by
           :func:`solve_static` with the wall friction in the direction of the steady slip
           (``axial_velocity`` [m/s], positive downhole; ``rotation_rate`` [rad/s]; the
           friction ellipse splits it), the drill line holding the top, and torsion left
           out, as in the stiff-string torque and drag (:mod:`exudrill.stiff_string`).
        2. The torque is then integrated from the bit up, ``T_e = TOB + sum_(j>e) r_j |f_t,j|``,
           and every node turned about its own axis by the twist ``sum T_e L_e / GJ_e`` below
           the top, whose angle ``-T_0 / K_i`` makes the controller's integrator carry the
           surface torque (as in the lumped string).  Turning an axisymmetric pipe about its
           axis leaves its bending and contact unchanged, so this is the equilibrium with
           torsion (up to the torsion-bending coupling of the twisted beam) without winding
           the string through tens of radians in pseudo-time (the beam's Newton iteration
           fails beyond ~1.5 rad per step, docs/beam_string.md).

        With ``wob`` [N] the bit is pushed by that force and the hole bottom placed where the
        bit contact carries it.

        Returns
        -------
        q, qt : ndarray, shape (6 (n+1),)
            Coordinates and velocities (translations global [m/s], angular velocities in the
            node frames [rad/s]).
        """
        if external_loads is not None and np.any(external_loads):
            raise ModelError("the beam string model does not take static loads of user "
                             "components")
        b = self.beam
        s = b.state
        s.reference_time = 0.0
        s.hook_position, s.hook_velocity, s.hook_acceleration = 0.0, 0.0, 0.0
        s.theta_setpoint, s.speed_setpoint, s.windup = 0.0, 0.0, 0.0
        s.speed_rate = 0.0
        s.rop = 0.0
        on_bottom = wob is not None and wob > 0.0
        bottom = s.bottom_md
        moving = bool(axial_velocity or rotation_rate)
        # friction in the direction of the steady slip; at rest none (as the lumped string:
        # the regularised law gives no friction at zero slip, and node velocities of the
        # pseudo-transient would turn it into a stiff damper)
        b.static_slip = (float(axial_velocity), float(rotation_rate)) if moving else None
        b.friction = moving
        # torsion is added afterwards (step 2); the moment of the axial friction about the
        # contact's circumferential axis and the wall climb are left out of the statics, as
        # in the stiff-string solve (exudrill.contact.WallContact)
        contact = b.contact
        saved_flags = (contact.axial_friction_moment, contact.lateral_friction,
                       contact.friction_torque)
        contact.axial_friction_moment = contact.lateral_friction = False
        contact.friction_torque = False
        if on_bottom:
            b.bit_force = float(wob)
            s.bottom_md = math.inf
        try:
            container = exu.SystemContainer()
            mbs = container.AddSystem()
            system = b.add_to(mbs)
            mbs.Assemble()
            solve_static(system, steps=self.static_steps)
            q, _ = system.coordinates()
            if rotation_rate:
                tob = 0.0
                if on_bottom:
                    tob = -float(self.bit_law.evaluate(float(wob), float(rotation_rate)).torque)
                q, surface_torque = self._twisted(q, tob)
                self._check_torque_limit(surface_torque)
                contact.friction_torque = True
                data = mbs.systemData
                full = np.asarray(data.GetODE2Coordinates())
                full[system.coordinate_index()] = q
                for configuration in (exu.ConfigurationType.Initial,
                                      exu.ConfigurationType.Current):
                    data.SetODE2Coordinates(full, configuration=configuration)
                solve_static(system, steps=self.static_steps, ramp=False)
                q, _ = system.coordinates()
        finally:
            b.static_slip = None
            b.friction = True
            (contact.axial_friction_moment, contact.lateral_friction,
             contact.friction_torque) = saved_flags
            b.bit_force = 0.0
            s.bottom_md = bottom
        self._check_torque_limit(self.top_drive.controller.integral_gain
                                 * (-self.beam.top_angle(q)))
        s.speed_setpoint = float(rotation_rate)
        s.hook_velocity = float(axial_velocity)
        if on_bottom:
            s.bottom_md = self.bit_md0 + self.bit_displacement(q) - wob / b.bottom_contact.stiffness
        q6 = q.reshape(-1, 6)
        rot = b.configuration(q6)[1]
        axes = rot[:, :, 0]
        qt6 = np.zeros_like(q6)
        qt6[:, :3] = float(axial_velocity) * axes
        if axial_velocity:
            # sliding along the bent string turns each node frame at v times the string's
            # curvature (the elements' relative rotations per length, as Exudyn measures
            # them); without it the start has spurious bending rates that the section
            # damping resists (a 0.2 rpm kick at the bit, measured)
            relative = rotation_vectors(np.einsum("nji,njk->nik", rot[:-1], rot[1:]))
            per_length = relative / b.element_length[:, None]
            qt6[:, 3:] = float(axial_velocity) * _to_nodes(per_length)
        qt6[:, 3] += float(rotation_rate)
        return q, qt6.reshape(-1)

    def _check_torque_limit(self, torque):
        limit = self.top_drive.controller.torque_limit
        if abs(torque) > limit:
            raise ModelError(f"the steady surface torque {abs(torque):.4g} N m exceeds the "
                             f"top-drive torque limit {limit:.4g} N m")

    def _twisted(self, q, tob):
        """``q`` with every node turned about its axis by the static twist (step 2 of
        :meth:`equilibrium`), and the surface torque [N m]; the friction is that of the
        model's prescribed slip, at the node and the pipe-body contacts."""
        b = self.beam
        g = self.geometry
        wall = b.contact_state(q)
        resisting = -b.contact.contact_radius * wall.friction_tangential  # [N m] per node
        below = np.cumsum(resisting[::-1])[::-1]
        element_torque = tob + below[1:]
        surface_torque = tob + below[0]
        body = b.body_contact_state(q)
        if body is not None:
            # the mid-span contact of element e sits where the element torque acts: half
            body_torque = -b.body_contact.body_radius * body.state.friction_tangential
            body_below = np.cumsum(body_torque[::-1])[::-1]
            element_torque = element_torque + body_below - 0.5 * body_torque
            surface_torque = surface_torque + body_below[0]
        gain = self.top_drive.controller.integral_gain
        top = -surface_torque / gain if gain > 0.0 else 0.0
        element_twist = element_torque * g.element_length / g.torsional_stiffness
        angle = top - np.concatenate([[0.0], np.cumsum(element_twist)])
        turn = rotation_matrices(angle[:, None] * np.array([1.0, 0.0, 0.0]))  # about x
        q6 = np.asarray(q, dtype=float).reshape(-1, 6).copy()
        _, rotation = b.configuration(q6)
        q6[:, 3:] = rotation_vectors(np.einsum("nij,njk->nik", rotation, turn)) - (
            b.reference_rotation)
        return q6.reshape(-1), float(surface_torque)

    # -------------------------------------------------------------- Exudyn
    def add_to(self, mbs, q0=None, qt0=None, *, fixed_top=False) -> BeamRunSystem:
        """Add the beam string to ``mbs`` starting at ``(q0, qt0)``; assembles ``mbs``."""
        if fixed_top:
            raise ConfigError("fixed_top is not available for the beam string model",
                              key="fixed_top")
        n = self.dof_count
        q0 = self.beam.initial_coordinates() if q0 is None else np.asarray(q0, float)
        qt0 = np.zeros(n) if qt0 is None else np.asarray(qt0, float)
        if q0.shape != (n,) or qt0.shape != (n,):
            raise ModelError(f"the beam string has {n} coordinates")
        system = self.beam.add_to(mbs, initial_velocity=qt0)
        for i, node in enumerate(system.nodes):
            mbs.SetNodeParameter(node, "initialCoordinates", list(q0[6 * i:6 * i + 6]))
        mbs.Assemble()
        self.system = BeamRunSystem(self, system)
        self._angles = self._raw_angles(q0.reshape(-1, 6))
        return self.system

    def adjust_solver_settings(self, settings, options):
        """Newton policy and tolerances of :func:`exudrill.string.beam.dynamic_settings`."""
        ti = settings.timeIntegration
        recommended = dynamic_settings(ti.endTime, ti.endTime / ti.numberOfSteps).timeIntegration
        newton = options.newton if options.newton is not None else self.default_newton
        ti.newton.useModifiedNewton = newton == "modified"
        ti.newton.relativeTolerance = recommended.newton.relativeTolerance
        ti.newton.absoluteTolerance = recommended.newton.absoluteTolerance
        # a spinning string makes a kept Jacobian stale after one step (docs/beam_string.md)
        ti.newton.modifiedNewtonJacUpdatePerStep = (
            recommended.newton.modifiedNewtonJacUpdatePerStep)
        settings.linearSolver.reuseAnalyzedPattern = True

    # -------------------------------------------------------------- per-step protocol
    def check_divergence(self, t, q, qt, max_axial_velocity, max_rotation_rate) -> str:
        """``""`` while the state is finite and within the limits, else where it diverged."""
        q6, qt6 = self._rows(q, qt)
        speed = np.linalg.norm(qt6[:, :3], axis=1)
        spin = np.linalg.norm(qt6[:, 3:], axis=1)
        bad = (~np.all(np.isfinite(q6), axis=1) | ~np.isfinite(speed) | ~np.isfinite(spin)
               | (speed > max_axial_velocity) | (spin > max_rotation_rate))
        if not bad.any():
            return ""
        index = np.flatnonzero(bad)
        first, last = int(index[0]), int(index[-1])
        md = self.node_md
        where = (f"node {first} (md {md[first]:.1f} m)" if first == last else
                 f"nodes {first}-{last} (md {md[first]:.1f}-{md[last]:.1f} m)")
        return (f"the solution diverged at t = {t:.6g} s at {where}: speed {speed[first]:.3g} "
                f"m/s, angular speed {spin[first]:.3g} rad/s; reduce the step")

    def accept_step(self, t, q, qt):
        """Commit an accepted step: top-drive anti-windup, rotation vectors to |theta| <= pi."""
        s = self.state
        ctrl = self.top_drive.controller
        q6, qt6 = self._rows(q, qt)
        error = s.speed_setpoint - qt6[0, 3]
        integral = s.theta_setpoint - self.beam.top_angle(q6) - s.windup
        s.windup += integral - ctrl.clamp_integral(error, integral)
        self._angles = self._unwrapped_angles(q6)
        if self.system is not None:
            self.system.beam_system.wrap_rotations(self.system.mbs)

    # -------------------------------------------------------------- outputs
    def _wob(self, q, qt):
        if not math.isfinite(self.state.bottom_md):
            return 0.0
        pen, rate = self.beam.bit_penetration(q, qt)
        return float(self.bottom_contact.force(pen, rate)[0])

    def readings(self, t, q, qt):
        """Hook load [N], WOB [N] and ROP [m/s] for the per-step hooks."""
        q6, qt6 = self._rows(q, qt)
        wob = self._wob(q6, qt6)
        rop = float(self.bit_law.evaluate(wob, qt6[-1, 3]).rop) if wob > 0.0 else 0.0
        hook = self.drawworks.hook_load(self.beam.line_force(t, q6, qt6), self.gravity)
        return float(hook), wob, rop

    def _element_torque_and_tension(self):
        """Section torque and axial force of every element at the current Exudyn state."""
        force, moment, _ = self.system.beam_system.element_outputs()
        # Exudyn's section moment about the axis is negative for a string driven clockwise
        # (seen from above) against the wall friction: flip it to exudrill's convention
        return force[:, 0], -moment[:, 0], np.hypot(moment[:, 1], moment[:, 2])

    def sensors(self, t, q, qt) -> Sensors:
        """Surface and bit readings (the current Exudyn state must be ``q``, ``qt``)."""
        q6, qt6 = self._rows(q, qt)
        b = self.beam
        wob = self._wob(q6, qt6)
        tob = -float(self.bit_law.evaluate(wob, qt6[-1, 3]).torque) if wob > 0.0 else 0.0
        line = b.line_force(t, q6, qt6)
        _, torque, _ = self._element_torque_and_tension()
        return Sensors(
            hook_load=float(self.drawworks.hook_load(line, self.gravity)),
            line_force=float(line),
            surface_torque=float(torque[0]),
            motor_torque=float(b.drive_torque(t, q6, qt6)),
            surface_speed=float(qt6[0, 3]),
            bit_speed=float(qt6[-1, 3]),
            wob=wob,
            tob=tob,
            bit_depth=self.bit_md0 + self.bit_displacement(q6),
            hole_depth=float(self.state.bottom_md),
            rop=float(self.state.rop),
            block_position=float(b.hook_setpoint(t)),
        )

    def profiles(self, t, q, qt) -> BeamProfileSet:
        """Profiles along the string (the current Exudyn state must be ``q``, ``qt``)."""
        q6, qt6 = self._rows(q, qt)
        b = self.beam
        tension, torque, bending = self._element_torque_and_tension()
        wob = self._wob(q6, qt6)
        tob = -float(self.bit_law.evaluate(wob, qt6[-1, 3]).torque) if wob > 0.0 else 0.0
        contact = b.contact_state(q6, qt6)
        wall_load = contact.normal_force.copy()
        in_contact = contact.normal_force > 0.0
        body = b.body_contact_state(q6, qt6)
        if body is not None:
            # the statically equivalent node load: half of each adjacent mid-span contact
            half = 0.5 * body.state.normal_force[:, None]
            wall_load += scatter_pairs(half, half)[:, 0]
            touching = (body.state.normal_force > 0.0).astype(float)[:, None]
            in_contact |= scatter_pairs(touching, touching)[:, 0] > 0.0
        return BeamProfileSet(
            tension=_to_nodes(tension, -(wob + self.fluid.bit_pressure_force)),
            torque=_to_nodes(torque, tob),
            axial_velocity=self._axial_velocity(q6, qt6),
            rotation_rate=qt6[:, 3].copy(),
            contact_force=wall_load,
            lateral_displacement=contact.distance.copy(),
            bending_moment=_to_nodes(bending),
            contact_state=in_contact.astype(float),
        )


class BeamRunSystem:
    """The beam string inside an Exudyn system, with the run protocol's accessors.

    Attributes
    ----------
    model : BeamSimulationModel
    beam_system : exudrill.string.beam.BeamStringSystem
        Item numbers, element outputs, rotation wrapping.
    mbs : exudyn.MainSystem
    """

    def __init__(self, model: BeamSimulationModel, beam_system):
        self.model = model
        self.beam_system = beam_system
        self.mbs = beam_system.mbs
        self.nodes = beam_system.nodes
        self._markers = {}

    def state(self, copy=True):
        """Current ``(q, q')`` of the beam nodes (always copies)."""
        return self.beam_system.coordinates()

    def marker(self, node_index, coordinate="rigid"):
        """A ``MarkerNodeRigid`` on a string node (created once, then reused).

        Attach your own Exudyn bodies and connectors (rigid-body joints, spring-dampers) to
        it; the beam nodes have no separate axial and rotation coordinates.
        """
        if coordinate != "rigid":
            raise ConfigError(f"the beam string's nodes are rigid-body nodes: use coordinate "
                              f"'rigid', got {coordinate!r}", key="coordinate")
        n = len(self.nodes)
        if not -n <= node_index < n:
            raise ConfigError(f"node index {node_index} outside 0..{n - 1}")
        i = node_index % n
        if i not in self._markers:
            self._markers[i] = self.mbs.AddMarker(MarkerNodeRigid(nodeNumber=self.nodes[i]))
        return self._markers[i]

    def node_md(self, node_index):
        """Reference measured depth of a string node [m]."""
        return float(self.model.node_md[node_index])


def _imbalance(value) -> Imbalance:
    if isinstance(value, Imbalance):
        return value
    if isinstance(value, dict):
        try:
            return Imbalance(**value)
        except TypeError as exc:
            raise ConfigError(f"bad imbalance {value!r}: {exc}",
                              key="string_options.imbalances") from None
    raise ConfigError(f"an imbalance is a mapping with node, mass, eccentricity and phase, got "
                      f"{value!r}", key="string_options.imbalances")

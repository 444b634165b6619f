"""Static stiff-string torque and drag with the 3-D beam string (Exudyn).

The soft-string model (:mod:`exudrill.torque_drag`) treats the string as a cable on the hole
axis: its wall force per length is ``|T kappa + w_perp|`` and the pipe's bending stiffness is
ignored.  A *stiff-string* model keeps the bending stiffness and the radial clearance: the
pipe is an elastic beam inside the hole that touches the wall where it must, so that stiff
pipe in a sharp dogleg, or a stabilised BHA, pushes harder (and at fewer points) on the wall
than a cable would (Ho 1988; Mitchell & Samuel 2009, sec. "stiff-string models").

Here the stiff string is the beam string of :mod:`exudrill.string.beam` in static equilibrium:
geometrically exact beams from an unstressed straight reference (so the well curvature bends
them), penalty contact with the wall at every node and at the pipe body between the nodes
(:mod:`exudrill.body_contact`) and the friction ellipse of
:mod:`exudrill.friction`.  Statics has no velocities, so the friction *direction* comes from
the prescribed slip of the operating mode, exactly as in the soft-string model (EXUDYN_NOTES,
"Statics"): pick-up ``v_a < 0`` (moving up), slack-off and sliding ``v_a > 0``, rotating
``v_t = omega r_c``, back-reaming both (its split ``tan(psi) = omega r_c / v`` as in
:func:`exudrill.torque_drag.solve`).  The slip is scaled to ``10^4`` times the friction law's
regularisation velocity so that the full Coulomb force ``mu N`` acts (the regularisation's
deficit is then < 1e-8).  The top node is held by an Exudyn joint (laterally, axially, in
direction and in rotation); its reaction gives the hook load and the surface torque.  WOB and
TOB are prescribed loads on the bit.  Gravity with buoyancy (effective-tension form, one mud
or two) loads the nodes.

The equilibrium is found by quasi-static implicit integration
(:func:`exudrill.string.beam.solve_static`; Exudyn's ``SolveStatic`` does not converge for
beams with large node rotations).

**Friction by a staggered iteration.**  With the friction forces inside Newton's iteration
the static problem converged slowly or not at all (the friction ``mu N`` of a penalty point
contact couples the penetration to the axial force with the non-symmetric stiffness
``mu k``, and many nodes float near the wall in curved and 3-D sections).  The equilibrium
is therefore solved without friction first; then the friction forces of that state are
applied as fixed nodal loads, the equilibrium is solved again from the last one, and so on
until the friction forces no longer change (a fixed-point iteration; it converges because
friction changes the wall forces only through the tension, a weak coupling: 3-8 updates).

**Torsion is decoupled.**  The wall contact of an axisymmetric pipe does not depend on its
twist, so the torque is integrated from the bit up from the circumferential friction forces
of the converged contact state, ``T(s) = TOB - sum_(nodes below s) r_c f_t`` (the same
integration as the soft-string model, with the stiff-string contact forces); the beams are
held against rotation at the top but carry no torque.  Solving the twist as well (several
radians over a long string) made the pseudo-transient iteration very slow without changing
the contact forces.  Two friction effects of point contacts are left out by default, both
non-symmetric couplings that make Newton's iteration slow or cycle: the moment of the axial
friction about the pipe axis (``-r_c f_a b``) and the circumferential friction *force*
``f_t b``, which makes a rotating pipe climb the wall (``wall_climb=True`` includes it; the
torque then drops by about ``1 / sqrt(1 + mu^2)`` in a straight inclined hole because the
pipe climbs to the angle where gravity balances friction).

References
----------
Ho, H.-S. (1988). An improved modeling program for computing the torque and drag in
    directional and deep wells. SPE 18047.
Mitchell, R.F., Samuel, R. (2009). How good is the torque/drag model? SPE Drill. Complet.
    24(1), 62-71 (SPE 105068).
Johancsik, C.A., Friesen, D.B., Dawson, R. (1984). Torque and drag in directional wells -
    prediction and measurement. J. Pet. Technol. 36, 987-992 (SPE 11380).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from .body_contact import PipeBodyContact, scatter_pairs
from .contact import PenaltyWall, WallContact, default_wall
from .errors import ConfigError, SolverError
from .friction import node_friction_factors
from .string.beam import BeamDamping, BeamProfiles, BeamStringModel, build, solve_static
from .string.geometry import StringGeometry
from .string.lumped import FluidField
from .torque_drag import GRAVITY, MODES, friction_arrays

#: Axial slip direction per mode (+1 downhole: running in), and whether the string rotates.
_AXIAL = {"pick_up": -1.0, "slack_off": 1.0, "rotating_off_bottom": 0.0,
          "rotating_on_bottom": 0.0, "sliding": 1.0, "back_reaming": -1.0}
_ROTATING = {"rotating_off_bottom", "rotating_on_bottom", "back_reaming"}
_ON_BOTTOM = {"rotating_on_bottom", "sliding"}
_SLIP_FACTOR = 1.0e4


@dataclass(frozen=True, eq=False)
class StiffStringResult:
    """Stiff-string torque and drag of one mode (SI).

    Attributes
    ----------
    mode : str
    hook_load : float
        Axial pull of the string on the top support [N] (effective tension at the top; with
        hydrostatic pressures from tvd 0 this is the soft-string ``hook_load``).
    surface_torque : float
        Torque the top applies to the string [N m] (positive clockwise from above).
    node_md, element_md : numpy.ndarray
        [m].
    tension, torque, bending_moment : numpy.ndarray
        Element axial force [N] (mid-point, effective tension), torque [N m] (integrated
        from the bit, module docstring), bending moment magnitude [N m] (mid-point).
    side_force : numpy.ndarray
        Wall normal force at the node contacts (tool joints) [N].
    side_force_per_length : numpy.ndarray
        Wall load per length of string at the nodes: the node force plus half the pipe-body
        forces of the adjacent elements, over the tributary length [N/m].
    profiles : BeamProfiles
        All beam profiles (lateral displacement, contact state ...).
    wob, tob : float
        [N], [N m].
    solve_time : float
        Wall-clock seconds of the static solve.
    iterations : int
        Friction updates of the staggered solve.
    system : BeamStringSystem
        The solved Exudyn system (e.g. for :func:`exudrill.viz3d.beam_string_picture`).
    """

    mode: str
    hook_load: float
    surface_torque: float
    node_md: np.ndarray
    element_md: np.ndarray
    tension: np.ndarray
    torque: np.ndarray
    bending_moment: np.ndarray
    side_force: np.ndarray
    side_force_per_length: np.ndarray
    profiles: BeamProfiles
    wob: float
    tob: float
    solve_time: float
    iterations: int = 0
    system: object = field(default=None, repr=False, compare=False)

    @property
    def body_side_force(self) -> np.ndarray:
        """Wall normal force of the pipe body at the element mid-points [N]."""
        return self.profiles.body_side_force

    @property
    def total_side_force(self) -> float:
        """Sum of all wall forces, node and pipe-body contacts [N]."""
        return self.profiles.total_side_force


def _slip(mode, friction_law, contact_radius, trip_speed, rotary_speed):
    """Prescribed (axial velocity [m/s], rotary speed [rad/s]) of a mode, scaled up."""
    axial = _AXIAL[mode]
    rotating = mode in _ROTATING
    v_reg = float(getattr(friction_law, "regularisation_velocity", 0.01))
    if mode == "back_reaming":
        v, omega = -abs(trip_speed), abs(rotary_speed)
    elif rotating:
        v, omega = 0.0, abs(rotary_speed)
    else:
        v, omega = axial, 0.0
    speed = float(np.max(np.hypot(v, omega * contact_radius)))
    scale = _SLIP_FACTOR * v_reg / speed
    return v * scale, omega * scale


def low_side_offset(geometry: StringGeometry, contact: WallContact,
                    fraction: float = 0.999) -> np.ndarray:
    """Offsets that put the nodes onto the low side of the hole, shape (n+1, 3) [m].

    ``fraction`` of the clearance along the low-side direction ``e_z - (e_z . t) t``; nodes in
    vertical hole (no low side) stay on the axis.  A start close to the static solution.
    """
    t = np.asarray(geometry.node_tangent, dtype=float)
    low = np.array([0.0, 0.0, 1.0])[None, :] - t[:, 2:3] * t
    norm = np.linalg.norm(low, axis=1)
    direction = np.where(norm[:, None] > 1e-3, low / np.maximum(norm, 1e-300)[:, None], 0.0)
    clearance = np.maximum(contact.clearance(contact.reference_md), 0.0)
    return fraction * clearance[:, None] * direction


def stiff_string_model(geometry: StringGeometry, *, mud_density_outside: float = 0.0,
                       mud_density_inside: float | None = None, friction=None,
                       wall: PenaltyWall | None = None, friction_law=None,
                       gravity: float = GRAVITY, wall_climb: bool = False,
                       body_contact: bool = False, contact_radius=None) -> BeamStringModel:
    """The beam string set up for static torque and drag (top fully held, no dynamics).

    Parameters
    ----------
    geometry : StringGeometry
    mud_density_outside, mud_density_inside : float
        Annulus and bore mud densities [kg/m^3] (inside defaults to outside).
    friction : None, float or mapping
        Friction factors as in :func:`exudrill.torque_drag.friction_arrays` (None: the
        geometry's section factors).
    wall : PenaltyWall, optional
        Wall contact law; default :func:`exudrill.contact.default_wall`.
    friction_law : object, optional
        Friction law (default the friction ellipse).
    gravity : float
        [m/s^2].
    wall_climb : bool
        Apply the circumferential friction force on the nodes (module docstring).
    body_contact : bool
        Contact of the pipe body at the element mid-points as well as at the nodes
        (:mod:`exudrill.body_contact`, default penalty law :func:`body_wall`).
    contact_radius : array_like, optional
        Radius touching the wall per node [m] (e.g. tool joints at some nodes of a fine mesh,
        the body elsewhere); default half the largest contact diameter of the adjacent
        elements.
    """
    if not isinstance(geometry, StringGeometry):
        raise ConfigError(f"expected a StringGeometry, got {type(geometry).__name__}",
                          key="geometry")
    for key, value in (("mud_density_outside", mud_density_outside),
                       ("mud_density_inside", mud_density_inside)):
        if value is not None and not (np.isfinite(value) and value >= 0.0):
            raise ConfigError(f"must be a finite non-negative density, got {value}", key=key)
    mu_axial, mu_rotational = friction_arrays(geometry, friction)
    h = geometry.element_length
    contact = WallContact(geometry, wall=wall if wall is not None else default_wall(geometry),
                          friction_law=friction_law,
                          mu_axial=node_friction_factors(mu_axial, h),
                          mu_rotational=node_friction_factors(mu_rotational, h),
                          contact_radius=contact_radius, axial_friction_moment=False,
                          friction_torque=False,
                          lateral_friction=bool(wall_climb))
    body = (PipeBodyContact(geometry, contact, mu_axial=mu_axial, mu_rotational=mu_rotational)
            if body_contact else False)
    fluid = FluidField(geometry.node_count, mud_density_outside,
                       mud_density_outside if mud_density_inside is None else mud_density_inside)
    return BeamStringModel(geometry, contact=contact, body_contact=body, friction=True,
                           top_axial="fixed",
                           top_rotation="fixed", fluid=fluid, gravity=gravity,
                           initial_offset=low_side_offset(geometry, contact),
                           damping=BeamDamping(axial_ratio=0.0, torsional_ratio=0.0,
                                               bending_ratio=0.0))


def stiff_string(geometry: StringGeometry, mode: str, *, mud_density_outside: float = 0.0,
                 mud_density_inside: float | None = None, wob: float = 0.0, tob: float = 0.0,
                 friction=None, trip_speed: float = 0.15, rotary_speed: float = 2.0 * np.pi,
                 wall: PenaltyWall | None = None, friction_law=None, gravity: float = GRAVITY,
                 wall_climb: bool = False, body_contact: bool = False, contact_radius=None,
                 pseudo_time: float = 1.0e4, steps: int = 20,
                 tolerance: float = 1e-4, max_iterations: int = 30) -> StiffStringResult:
    """Stiff-string torque and drag of one operating mode.

    Parameters
    ----------
    geometry : StringGeometry
        The discretised string (node 0 at the top).
    mode : str
        One of :data:`exudrill.torque_drag.MODES`.
    mud_density_outside, mud_density_inside : float
        [kg/m^3].
    wob, tob : float
        Weight [N] and torque [N m] on bit (``rotating_on_bottom``; ``sliding`` takes WOB).
    friction : None, float or mapping
        Friction factors (see :func:`exudrill.torque_drag.friction_arrays`).
    trip_speed, rotary_speed : float
        Only their ratio matters (back-reaming split) [m/s], [rad/s].
    wall, friction_law :
        Contact law and friction law (defaults: scaled penalty wall, friction ellipse).
    gravity : float
        [m/s^2].
    wall_climb : bool
        Let the circumferential friction push a rotating pipe up the wall (slower).
    body_contact : bool
        Pipe-body contact between the nodes (:mod:`exudrill.body_contact`).
    contact_radius : array_like, optional
        Radius touching the wall per node [m] (see :func:`stiff_string_model`).
    pseudo_time, steps :
        Quasi-static integration (:func:`exudrill.string.beam.solve_static`).
    tolerance, max_iterations :
        The friction forces are frozen as nodal loads and updated until they change by less
        than ``tolerance`` times their largest value (module docstring).

    Returns
    -------
    StiffStringResult

    Raises
    ------
    ConfigError
        Unknown mode, a negative or misplaced WOB/TOB, bad densities.
    SolverError
        If the static solve fails.
    """
    if mode not in MODES:
        raise ConfigError(f"expected one of {', '.join(MODES)}, got {mode!r}", key="mode")
    for key, value in (("wob", wob), ("tob", tob)):
        if not (np.isfinite(value) and value >= 0.0):
            raise ConfigError(f"must be a finite non-negative number, got {value}", key=key)
    if wob and mode not in _ON_BOTTOM:
        raise ConfigError(f"weight on bit needs an on-bottom mode (rotating_on_bottom or "
                          f"sliding), not {mode}", key="wob")
    if tob and mode != "rotating_on_bottom":
        raise ConfigError(f"torque on bit needs mode rotating_on_bottom, not {mode}", key="tob")
    if not (trip_speed > 0.0 and rotary_speed > 0.0):
        raise ConfigError("trip_speed and rotary_speed must be > 0", key="speeds")
    model = stiff_string_model(geometry, mud_density_outside=mud_density_outside,
                               mud_density_inside=mud_density_inside, friction=friction,
                               wall=wall, friction_law=friction_law, gravity=gravity,
                               wall_climb=wall_climb, body_contact=body_contact,
                               contact_radius=contact_radius)
    model.static_slip = _slip(mode, model.contact.friction_law, model.contact.contact_radius,
                              trip_speed, rotary_speed)
    model.bit_force = float(wob)
    _, system = build(model)
    start = time.perf_counter()
    iterations = _solve_with_frozen_friction(system, pseudo_time, steps, tolerance,
                                             max_iterations)
    elapsed = time.perf_counter() - start
    force, _ = system.joint_reaction(0)
    profiles = system.profiles()
    torque, surface_torque = integrated_torque(model, profiles, tob)
    return StiffStringResult(
        mode=mode, hook_load=float(force[0]), surface_torque=surface_torque,
        node_md=profiles.node_md, element_md=profiles.element_md, tension=profiles.tension,
        torque=torque, bending_moment=profiles.bending_moment,
        side_force=profiles.side_force, side_force_per_length=profiles.side_force_per_length,
        profiles=profiles, wob=float(wob), tob=float(tob), solve_time=elapsed,
        iterations=iterations, system=system)


def integrated_torque(model: BeamStringModel, profiles, tob: float):
    """Torque from the bit up, from the circumferential friction of the node and pipe-body
    contacts (torsion decoupled, module docstring).

    ``T_e = TOB - sum_(nodes j > e) r_j f_t,j - sum_(elements k > e) r_k f_t,k - r_e f_t,e / 2``
    (the mid-span contact of element ``e`` sits where its torque is reported).

    Returns
    -------
    torque : numpy.ndarray, shape (n,)
        Element torque [N m].
    surface_torque : float
        [N m].
    """
    node_torque = -model.contact.contact_radius * profiles.friction_tangential
    below = np.cumsum(node_torque[::-1])[::-1]
    torque = float(tob) + below[1:]
    surface = float(tob) + float(below[0])
    if model.body_contact is not None:
        body_torque = -model.body_contact.body_radius * profiles.body_friction_tangential
        body_below = np.cumsum(body_torque[::-1])[::-1]
        torque = torque + body_below - 0.5 * body_torque
        surface += float(body_below[0])
    return torque, surface


def friction_loads(model: BeamStringModel, q) -> np.ndarray:
    """Wall friction loads on the nodes for coordinates ``q`` and the model's static slip.

    The friction of the pipe-body contacts goes to the nodes by eq. (2) of
    :mod:`exudrill.body_contact`.

    Returns
    -------
    numpy.ndarray, shape (n+1, 6)
        Global friction forces [N] (axial, and circumferential with ``wall_climb``) and
        moments [N m].
    """
    x, rotation = model.configuration(q)
    zero = np.zeros_like(x)
    slip = model.static_slip
    kwargs = dict(friction=True, prescribed_axial_velocity=slip[0],
                  prescribed_rotation_rate=slip[1])
    state = model.contact.evaluate(x, zero, zero, **kwargs)
    loads = np.zeros((x.shape[0], 6))
    loads[:, :3] = state.force + state.normal_force[:, None] * state.normal
    loads[:, 3:] = state.moment
    if model.body_contact is not None:
        result, _ = model.body_contact.evaluate(x, zero, rotation[:, :, 0], zero, **kwargs)
        body = result.state
        friction = body.force + body.normal_force[:, None] * body.normal
        load_i, load_j = model.body_contact.node_loads(friction, body.moment,
                                                       rotation[:-1, :, 0],
                                                       rotation[1:, :, 0], result.lever)
        loads += scatter_pairs(load_i, load_j)
    return loads


def _solve_with_frozen_friction(system, pseudo_time, steps, tolerance, max_iterations):
    """Frictionless equilibrium, then friction frozen as loads and updated until steady.

    Returns the number of friction updates.
    """
    model = system.model
    base = model.point_loads.copy()
    base_moments = model.point_moments.copy()
    model.friction = False
    try:
        solve_static(system, pseudo_time=pseudo_time, steps=steps)
        previous = np.zeros((base.shape[0], 6))
        for iteration in range(1, max_iterations + 1):
            q, _ = system.coordinates()
            loads = friction_loads(model, q)
            change = float(np.max(np.abs(loads - previous)))
            scale = float(np.max(np.abs(loads)))
            if iteration > 1 and change <= tolerance * max(scale, 1.0):
                return iteration - 1
            model.point_loads[:] = base + loads[:, :3]
            model.point_moments[:] = base_moments + loads[:, 3:]
            solve_static(system, pseudo_time=pseudo_time, steps=max(4, steps // 2), ramp=False)
            previous = loads
    finally:
        model.point_loads[:] = base
        model.point_moments[:] = base_moments
        model.friction = True
    raise SolverError(f"the friction forces did not settle in {max_iterations} updates "
                      f"(last change {change:.3g} N of {scale:.3g} N)")


def stiff_string_modes(geometry: StringGeometry, modes=("pick_up", "slack_off",
                                                        "rotating_off_bottom"), **options):
    """:func:`stiff_string` for several modes; returns ``{mode: StiffStringResult}``."""
    return {mode: stiff_string(geometry, mode, **options) for mode in modes}

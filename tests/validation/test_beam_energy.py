"""Energy checks of the 3-D beam string: "only damping removes energy" (model check 3).

:mod:`exudrill.string.beam_energy` writes every energy and power term of the beam string down
from the node states, without the model's force function; these tests check each term
against Exudyn and then the balance of whole runs:

* the strain energy is the element's own (Exudyn's strain and section-force outputs, and its
  internal forces are the gradient of our energy); the kinetic energy is Exudyn's (consistent)
  mass matrix; the wall potential is the penalty law's spring;
* free vibration without damping or friction (a twisted string released in a curved hole,
  gravity and buoyancy, wall contact, a lateral kick): ``T + U + V + V_c`` stays constant
  within 3e-3 of the energy exchanged, and the error is the step's (it falls about as ``dt^2``);
* with section, fluid and wall damping and wall friction, ``E(t) + W_dissipated(t) = E(0)``
  within 5e-3 of the dissipated work, every mechanism takes a real share and ``E`` never rises;
* driven by a top-drive torque while the block lowers the string, the motor and hook work
  close the balance as well.

Time integration: Exudyn's Lie-group generalized-alpha with spectral radius 1 (the
trapezoidal rule, no numerical dissipation: Newmark's average acceleration).  It is not
unconditionally stable here: at Nyquist frequency the transverse angular velocities of a
spinning node grow (measured: the bit unwinding at 13 rad/s after a 5 kN m twist blew up after
0.3 s at 2 ms steps; after the 1 kN m twist used here the growth shows only after ~0.8 s), the
instability docs/beam_string.md sec. 2 item 3 reports for rotating strings.  The runs below
therefore release a 1 kN m twist and last 0.5 s.  Smooth initial fields matter: node shifts
without the matching frame turns (or a prescribed twist of a bent string) put energy into the
element's shear modes (kHz), where the first step of generalized-alpha overshoots.
"""

import time

import exudyn as exu
import numpy as np
import pytest

from exudrill.contact import (
    PenaltyWall,
    WallContact,
    cross,
    default_wall,
    rotation_matrices,
    rotation_vectors,
    tributary_length,
)
from exudrill.errors import ModelError
from exudrill.string import beam_energy as be
from exudrill.string.beam import BeamDamping, BeamStringModel, build, run_dynamic, solve_static
from exudrill.string.lumped import FluidField
from exudrill.string.synthetic import UniformSection, planar_geometry

PIPE = dict(outer_diameter=0.127, inner_diameter=0.1086)      # 5" drill pipe body
COLLAR = dict(outer_diameter=0.1651, inner_diameter=0.0714)   # 6 1/2" x 2 13/16" collar
MUD = 1200.0  # kg/m^3


# ------------------------------------------------------------------------------ helpers
def _short_geometry():
    """80 m (60 m pipe, 20 m collar) in a 10 deg/30 m build, 10 m elements."""
    return planar_geometry([UniformSection(60.0, **PIPE), UniformSection(20.0, **COLLAR)], 10.0,
                           start_inclination=0.5, build_rate=np.radians(10.0) / 30.0)


def _perturbed(model, seed=1):
    """The string on the well path, shifted by ~1 cm and turned by ~0.03 rad per node, with
    random velocities (m/s, rad/s)."""
    rng = np.random.default_rng(seed)
    nn = model.node_count
    q = model.initial_coordinates().reshape(nn, 6)
    q = q + np.hstack([rng.normal(0.0, 0.01, (nn, 3)), rng.normal(0.0, 0.03, (nn, 3))])
    return q, rng.normal(0.0, 1.0, (nn, 6))


def _set_state(system, q, qt):
    """Write the beam coordinates into Exudyn's current and initial configurations."""
    mbs = system.mbs
    index = system.coordinate_index()
    full = np.asarray(mbs.systemData.GetODE2Coordinates()).copy()
    full[index] = np.asarray(q).reshape(-1)
    full_t = np.zeros_like(full)
    full_t[index] = np.asarray(qt).reshape(-1)
    for configuration in (exu.ConfigurationType.Current, exu.ConfigurationType.Initial):
        mbs.systemData.SetODE2Coordinates(full, configuration=configuration)
        mbs.systemData.SetODE2Coordinates_t(full_t, configuration=configuration)


def _exudyn_rhs_and_mass(system, q, qt):
    """Exudyn's ODE2 right-hand side (n+1, 6) and mass matrix of the beam coordinates."""
    _set_state(system, q, qt)
    solver = exu.MainSolverStatic()
    settings = exu.SimulationSettings()
    settings.solution.file.write = False
    settings.staticSolver.verboseMode = 0
    solver.InitializeSolver(system.mbs, settings)
    index = system.coordinate_index()
    solver.ComputeODE2RHS(system.mbs)
    rhs = np.asarray(solver.GetSystemResidual())[index].reshape(-1, 6)
    solver.ComputeMassMatrix(system.mbs)
    mass = np.asarray(solver.GetSystemMassMatrix())[np.ix_(index, index)]
    return rhs, mass


def _turned(model, q, node, axis, angle):
    """``q`` with node ``node`` turned by ``angle`` about its own axis ``axis`` (Lie group)."""
    out = np.array(q, dtype=float).reshape(model.node_count, 6)
    rot = rotation_matrices(model.reference_rotation[node] + out[node, 3:])[0]
    step = np.zeros((1, 3))
    step[0, axis] = angle
    turned = rot @ rotation_matrices(step)[0]
    out[node, 3:] = rotation_vectors(turned[None])[0] - model.reference_rotation[node]
    return out


# ------------------------------------------------------------------------------ the terms
@pytest.mark.parametrize("reference", ["straight", "curved"])
def test_strains_and_strain_energy_agree_with_exudyn_outputs(reference):
    """Our strains (SE(3) logarithm of the node pair, Sonneville et al. 2014) against Exudyn's
    ``StrainLocal`` (Voigt order: ``Gamma_x`` at 0, ``Gamma_y`` at 5, ``Gamma_z`` at 4) and
    ``CurvatureLocal`` within 1e-12 (measured 1e-15), and the element energy against
    ``L/2 (Gamma . N + K . M)`` from Exudyn's section forces within 1e-9 relative (measured
    2e-13), for a string shifted and turned off the well path; both references (the curved
    one subtracts the reference strains, as the element does)."""
    model = BeamStringModel(_short_geometry(), wall_contact=False, gravity=0.0, supports=[],
                            reference=reference)
    _, system = build(model)
    q, qt = _perturbed(model)
    _set_state(system, q, qt)
    get = system.mbs.GetObjectOutputBody
    ovt = exu.OutputVariableType
    outputs = {name: np.array([get(e, getattr(ovt, name), [0.0, 0.0, 0.0])
                               for e in system.elements])
               for name in ("StrainLocal", "CurvatureLocal", "ForceLocal", "TorqueLocal")}
    gamma, kappa = be.element_strains(model, q)
    exudyn_gamma = outputs["StrainLocal"][:, [0, 5, 4]]
    assert np.max(np.abs(gamma)) > 1e-3  # strained: shifts of 1 cm over 10 m elements
    assert np.max(np.abs(gamma - exudyn_gamma)) < 1e-12
    assert np.max(np.abs(kappa - outputs["CurvatureLocal"])) < 1e-12
    work = 0.5 * model.element_length * (
        np.sum(outputs["ForceLocal"] * exudyn_gamma, axis=1)
        + np.sum(outputs["TorqueLocal"] * outputs["CurvatureLocal"], axis=1))
    energy = be.element_strain_energy(model, q)
    np.testing.assert_allclose(energy, work, rtol=1e-9, atol=1e-9 * energy.max())


def test_strain_energy_gradient_is_exudyns_internal_force():
    """Central differences of our strain energy (positions +-1e-7 m, node frames turned by
    +-1e-7 rad about their own axes, the variations of Exudyn's Lie-group coordinates) equal
    minus Exudyn's ODE2 right-hand side at rest without loads, within 1e-5 of the largest
    force and moment (measured 2e-7): the element is hyperelastic with our energy."""
    model = BeamStringModel(_short_geometry(), wall_contact=False, gravity=0.0, supports=[])
    _, system = build(model)
    q, qt = _perturbed(model)
    rhs, _ = _exudyn_rhs_and_mass(system, q, np.zeros_like(qt))
    h = 1e-7
    gradient = np.zeros_like(q)
    for node in range(model.node_count):
        for k in range(6):
            if k < 3:
                plus, minus = q.copy(), q.copy()
                plus[node, k] += h
                minus[node, k] -= h
            else:
                plus = _turned(model, q, node, k - 3, h)
                minus = _turned(model, q, node, k - 3, -h)
            gradient[node, k] = (be.strain_energy(model, plus)
                                 - be.strain_energy(model, minus)) / (2.0 * h)
    for part in (slice(0, 3), slice(3, 6)):
        scale = np.max(np.abs(rhs[:, part]))
        assert np.max(np.abs(gradient[:, part] + rhs[:, part])) < 1e-5 * scale


def test_kinetic_energy_is_exudyns_consistent_mass_matrix():
    """``1/2 qt^T M(q) qt`` with Exudyn's mass matrix (beams, top-drive inertia and block mass
    of the load object) equals :func:`kinetic_energy` within 1e-12 relative (measured 1e-16)
    for random velocities of a shifted, turned string.  The matrix is the consistent one
    (exudyn 1.13.6): the translational coupling of the first element's nodes is
    ``rho A L / 6``, not the zero of a lumped mass."""
    g = _short_geometry()
    model = BeamStringModel(g, wall_contact=False, gravity=0.0)
    _, system = build(model)
    q, qt = _perturbed(model)
    _, mass = _exudyn_rhs_and_mass(system, q, qt)
    v = qt.reshape(-1)
    assert be.kinetic_energy(model, q, qt) == pytest.approx(0.5 * v @ mass @ v, rel=1e-12)
    coupling = g.linear_mass[0] * model.element_length[0] / 6.0
    assert mass[0, 6] == pytest.approx(coupling, rel=1e-12)
    block, inertia = be._extra_masses(model)
    assert (block, inertia) == (model.drawworks.block_mass, model.top_drive.inertia)


def test_exudyns_quadratic_velocity_vector_leaves_the_mass_matrix_power():
    """Exudyn's gyroscopic forces ``Q_v`` (RHS at rest minus RHS with velocities) do no power
    (``|qt . Q_v| < 1e-8 T / 1 s``), so the equations change ``T`` by ``1/2 qt^T dM/dt qt`` of
    the configuration-dependent rotary mass; :func:`mass_matrix_power` (differences of our
    ``T``) equals that term from Exudyn's own mass matrices, ``M(q(+h)) - M(q(-h))``, within
    1e-4 relative (measured 1e-5)."""
    model = BeamStringModel(_short_geometry(), wall_contact=False, gravity=0.0, supports=[])
    _, system = build(model)
    q, qt = _perturbed(model)
    rhs_moving, mass = _exudyn_rhs_and_mass(system, q, qt)
    rhs_rest, _ = _exudyn_rhs_and_mass(system, q, np.zeros_like(qt))
    v = qt.reshape(-1)
    kinetic = 0.5 * v @ mass @ v
    assert abs(v @ (rhs_rest - rhs_moving).reshape(-1)) < 1e-8 * kinetic
    h = 1e-6
    _, mass_plus = _exudyn_rhs_and_mass(system, be.advance(model, q, qt, h), qt)
    _, mass_minus = _exudyn_rhs_and_mass(system, be.advance(model, q, qt, -h), qt)
    exudyn_power = 0.5 * v @ ((mass_plus - mass_minus) / (2.0 * h)) @ v
    assert abs(exudyn_power) > 1e-6 * kinetic  # the term exists (1 rad/s rates)
    assert be.mass_matrix_power(model, q, qt) == pytest.approx(exudyn_power, rel=1e-4)


def test_penalty_potential_is_the_wall_spring():
    """The derivative of the wall potential (4) is the penalty law's normal force without
    damping, ``PenaltyWall.normal_force(delta, 0)``, below, across and above the smoothing
    penetration ``s``, within 1e-6 relative (central differences of 1e-9 m)."""
    wall = PenaltyWall(stiffness=np.array([2e7, 5e6, 1e7, 3e7]), damping=1e4, transition=1e-4)
    delta = np.array([-1e-3, 3e-5, 1.2e-4, 2e-3])
    h = 1e-9
    slope = (be.penalty_potential(wall, delta + h) - be.penalty_potential(wall, delta - h)) / (
        2.0 * h)
    force = wall.normal_force(delta, np.zeros_like(delta))
    np.testing.assert_allclose(slope, force, rtol=1e-6, atol=1e-9 * force.max())
    assert be.penalty_potential(wall, delta)[0] == 0.0


def test_bad_input_is_refused():
    """Wrong sizes, non-finite states, objects that are not a beam model and models whose
    loads the balance does not cover raise ModelError naming the argument or the term."""
    model = BeamStringModel(_short_geometry(), wall_contact=False, gravity=0.0, supports=[])
    q = model.initial_coordinates()
    with pytest.raises(ModelError, match="q must hold"):
        be.strain_energy(model, q[:-1])
    with pytest.raises(ModelError, match="qt is not finite"):
        be.kinetic_energy(model, q, np.full_like(q, np.nan))
    with pytest.raises(ModelError, match="BeamStringModel"):
        be.strain_energy(object(), q)
    with pytest.raises(ModelError, match="ramp_time"):
        be.BeamEnergyBudget(BeamStringModel(_short_geometry(), wall_contact=False,
                                            ramp_time=1.0))
    with pytest.raises(ModelError, match="body_contact"):
        be.BeamEnergyBudget(BeamStringModel(_short_geometry(), body_contact=True))


# ------------------------------------------------------------------------------ runs
def _released_string(*, damped, step, end_time=0.5, drive=False):
    """A twisted, kicked string released in a curved hole; returns its energy budget and the
    CPU seconds of the integration.

    360 m (300 m of 5" pipe, 60 m of collars, 20 m elements) in an 8.5" hole building
    3 deg/30 m from 23 deg, 1.2 sg mud, wall contact at every node, top clamped.  Start: the
    static equilibrium under a 1 kN m bit torque (pseudo-transient statics), the torque then
    removed, and a lateral velocity ``0.1 sin(pi s/L)`` m/s toward the frames' y axis (the
    high side) with the matching frame spin ``w = t x dv/ds`` (no shear rate).  Undamped:
    elastic wall (no dashpot), no friction, no damping.  Damped: the default wall (20 %
    dashpot ratio), wall friction (ellipse, mu 0.25), section damping (2 % axial, 5 %
    torsional at the first modes, 5 % bending at 2 Hz) and fluid drag (50 N s/m, 10 N s/m,
    1 N m s per m).  ``drive``: the top hangs on the drill line (block lowered at 0.2 m/s)
    and turns under a prescribed 1.5 kN m torque, no bit torque.
    """
    g = planar_geometry([UniformSection(300.0, **PIPE), UniformSection(60.0, **COLLAR)], 20.0,
                        start_inclination=0.4, build_rate=np.radians(3.0) / 30.0,
                        friction=0.25)
    nn = g.node_count
    if damped:
        wall = default_wall(g)
        damping = BeamDamping(axial_ratio=0.02, torsional_ratio=0.05, bending_ratio=0.05,
                              bending_frequency=2.0, fluid_lateral=50.0, fluid_axial=10.0,
                              fluid_torsional=1.0)
    else:
        wall = PenaltyWall(stiffness=1e6 * tributary_length(g.element_length), damping=0.0,
                           transition=1e-4)
        damping = BeamDamping(0.0, 0.0, 0.0)
    model = BeamStringModel(g, contact=WallContact(g, wall=wall), friction=damped,
                            top_axial="block" if drive else "fixed",
                            top_rotation="torque" if drive else "fixed",
                            damping=damping, section_damping=damped,
                            fluid=FluidField(nn, MUD), bit_torque=0.0 if drive else 1000.0)
    _, system = build(model)
    mbs = system.mbs
    # the static start holds no damping loads (they vanish at rest anyway)
    section, model.section_damping = model.section_damping, None
    solve_static(system)
    model.section_damping = section
    model.bit_torque = 0.0
    model.top_torque = 1500.0 if drive else 0.0
    q0, _ = system.coordinates()
    q0 = q0.reshape(nn, 6)
    _, rot = model.configuration(q0)
    s = g.node_md - g.node_md[0]
    kick = 0.0 if drive else 0.1
    v = kick * np.sin(np.pi * s / s[-1])[:, None] * rot[:, :, 1]
    qt0 = np.zeros_like(q0)
    qt0[:, :3] = v
    qt0[:, 3:] = np.einsum("nji,nj->ni", rot, cross(rot[:, :, 0], np.gradient(v, s, axis=0)))
    full = np.zeros(mbs.systemData.ODE2Size())
    full[system.coordinate_index()] = qt0.reshape(-1)
    mbs.systemData.SetODE2Coordinates_t(full, configuration=exu.ConfigurationType.Initial)
    budget = be.BeamEnergyBudget(model)
    budget.start(0.0, q0, qt0)
    post_step = system.post_step

    def account(mbs_, t):  # run_dynamic's recorder calls system.post_step after each step
        post_step(mbs_, t)
        q, qt = system.coordinates()
        budget.update(t, q, qt)
        return True

    system.post_step = account
    start = time.process_time()
    run_dynamic(system, end_time, step, spectral_radius=1.0, tolerance=1e-8,
                absolute_tolerance=1e-3, modified_newton=False,
                hook_velocity_schedule=(lambda t: 0.2) if drive else None)
    return budget, time.process_time() - start


@pytest.fixture(scope="module")
def undamped_runs():
    return {step: _released_string(damped=False, step=step)[0] for step in (1e-3, 2e-3)}


def test_free_vibration_conserves_energy(undamped_runs):
    """Without damping and friction, ``E = T + U + V + V_c`` (kinetic with Exudyn's mass,
    strain, weights with buoyancy, elastic wall) stays within 3e-3 of the energy exchanged
    (the largest swing of one kind, ~170 J; measured 7.2e-4 at 1 ms steps) over 0.5 s of
    torsional unwinding, lateral vibration and wall contact; every kind swings by more than
    10 % of that scale (the check exchanges energy among all four).  The element's spurious
    mass-matrix work stays below 1e-6 of the scale here (small rotation rates)."""
    budget = undamped_runs[1e-3]
    scale = budget.exchanged()
    assert scale > 100.0  # J
    for name in ("kinetic", "strain", "loads", "contact"):
        assert np.ptp([getattr(e, name) for e in budget.terms]) > 0.1 * scale
    assert np.max(np.abs(budget.residual())) < 3e-3 * scale
    assert abs(budget.work["mass_matrix"]) < 1e-6 * scale
    assert abs(budget.dissipated[-1]) < 1e-12 * scale  # no dashpot, no friction, no damping


def test_conservation_error_is_the_time_steps(undamped_runs):
    """The conservation error of the trapezoidal rule falls with the step: 2 ms against 1 ms
    by a factor > 2.5 (measured 3.1; 4 for second order).  A missing or wrong energy term
    would leave an error independent of the step."""
    coarse = np.max(np.abs(undamped_runs[2e-3].residual()))
    fine = np.max(np.abs(undamped_runs[1e-3].residual()))
    assert coarse > 2.5 * fine


def test_only_damping_removes_energy_from_the_beam_string():
    """With section, fluid and wall damping and wall friction: ``E(t) + W_dissipated(t)``
    equals ``E(0)`` within 5e-3 of the dissipated work at every step (measured 2.4e-3 at 1 ms,
    5.9e-4 at 0.5 ms: the quadrature of the powers); the dissipated work exceeds 5 % of the
    energy exchanged (measured 91 J), each mechanism takes more than 5 % of it (section 9 %,
    fluid 23 %, wall dashpot 17 %, friction 51 %), no dissipated power is negative, and ``E``
    never rises by more than 1e-4 of the exchanged energy in a step."""
    budget, cpu = _released_string(damped=True, step=1e-3)
    dissipated = budget.dissipated[-1]
    scale = budget.exchanged()
    assert dissipated > 0.05 * scale
    assert np.max(np.abs(budget.residual())) < 5e-3 * dissipated
    for mechanism in be.BeamEnergyBudget.DISSIPATION:
        assert budget.work[f"dissipated_{mechanism}"] > 0.05 * dissipated
    assert np.max(np.diff(budget.energy)) < 1e-4 * scale
    assert np.min(np.diff(budget.dissipated)) > -1e-12 * scale
    assert abs(budget.source_work[-1]) < 1e-6 * dissipated  # clamped top: no sources


def test_drive_and_hook_work_close_the_balance():
    """Driven: a 1.5 kN m top-drive torque (top-drive inertia in T) turns the string while
    the drill line lowers it at 0.2 m/s (block mass in T and V); with all damping on,
    ``E(t) + W_dissipated - W_motor - W_hook = E(0)`` within 1e-4 of the hook's work
    (measured 1.7e-5), the motor puts energy in and the line takes more out (the weight
    released as the string is lowered)."""
    budget, _ = _released_string(damped=True, step=1e-3, drive=True)
    motor, hook = budget.work["source_motor"], budget.work["source_hook"]
    assert motor > 50.0  # J
    assert hook < -10.0 * motor
    assert np.max(np.abs(budget.residual())) < 1e-4 * abs(hook)

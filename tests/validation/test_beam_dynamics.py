"""Beam-string dynamics: natural frequencies and the imbalance (whirl) response.

* A free-end string clamped at the top has axial and torsional natural frequencies
  ``f_k = (2k - 1) c / (4 L)`` with ``c = sqrt(EA / m')`` and ``sqrt(GJ / rho J)`` (the
  fixed-free rod: e.g. Rao, Vibration of Continuous Systems, 2007, longitudinal vibration of
  bars and torsional vibration of shafts), 1 %.
* A rotating BHA with a mass imbalance near the bit: the forced response to an imbalance is a
  synchronous whirl, at the rotation frequency (the Jeffcott rotor; Genta, Dynamics of
  Rotating Systems, 2005, ch. 3, unbalance response): the bit's lateral displacement turns
  forward at the rotary speed.  Without imbalance no lateral motion appears.
"""

import numpy as np
import pytest

from exudrill.string.beam import (
    BeamDamping,
    BeamStringModel,
    Imbalance,
    build,
    linear_modes,
    run_dynamic,
    solve_static,
)
from exudrill.string.synthetic import UniformSection, planar_geometry


def test_axial_and_torsional_natural_frequencies_of_a_free_end_string():
    length = 1000.0
    g = planar_geometry([UniformSection(length)], 20.0, start_inclination=0.5 * np.pi)
    # along x with the first frame at the identity: node rotations stay small (linear_modes)
    model = BeamStringModel(g, wall_contact=False, gravity=0.0, supports=[],
                            first_normal=[0.0, 1.0, 0.0])
    _, system = build(model)
    frequencies, shapes = linear_modes(system, clamped_nodes=(0,))
    share = np.sum(shapes**2, axis=0)
    share /= share.sum(axis=0)
    axial = frequencies[share[0] > 0.9]
    torsional = frequencies[share[3] > 0.9]
    c_axial = np.sqrt(g.axial_stiffness[0] / g.linear_mass[0])
    c_torsion = np.sqrt(g.torsional_stiffness[0] / g.polar_inertia[0])
    for k in (1, 2, 3):
        assert axial[k - 1] == pytest.approx((2 * k - 1) * c_axial / (4.0 * length), rel=0.01)
        assert torsional[k - 1] == pytest.approx((2 * k - 1) * c_torsion / (4.0 * length),
                                                 rel=0.01)


def _rotating_bha(imbalances, end_time=8.0):
    g = planar_geometry([UniformSection(60.0, 0.2032, 0.0714, name="collar")], 3.0,
                        hole_diameter=0.3112, friction=0.25)
    # fluid damping only: section (internal) damping of a spinning pipe turns its static sag
    # sideways (the rotating-damping effect of rotordynamics, Genta 2005 ch. 3: 14 um at the
    # bit here), which would blur the control run's "no lateral motion without imbalance"
    model = BeamStringModel(g, top_axial="fixed", top_rotation="speed", imbalances=imbalances,
                            damping=BeamDamping(bending_ratio=0.05, fluid_lateral=200.0),
                            section_damping=False)
    _, system = build(model)
    solve_static(system)
    run = run_dynamic(system, end_time, 5e-3,
                      speed_schedule=lambda t: 2.0 * np.pi * min(t, 1.0))
    return run.arrays()


def test_imbalance_gives_a_synchronous_forward_whirl():
    rotary_hz = 1.0
    data = _rotating_bha([Imbalance(node=-2, mass=5.0, eccentricity=0.05)])
    late = data["time"] > 4.0
    time = data["time"][late]
    lateral = data["bit_lateral"][late]
    # the top drive keeps 60 rpm and the string has passed the 2 pi rotation-vector limit
    assert data["bit_speed"][-1] == pytest.approx(2.0 * np.pi, rel=0.01)
    # whirl: the angle of the lateral displacement advances at the rotary speed
    angle = np.unwrap(np.arctan2(lateral[:, 1], lateral[:, 0]))
    whirl_hz = np.polyfit(time, angle, 1)[0] / (2.0 * np.pi)
    assert whirl_hz == pytest.approx(rotary_hz, rel=0.03)
    # the spectrum of one lateral component peaks at the rotary frequency
    x = lateral[:, 0] - lateral[:, 0].mean()
    pad = 16 * x.size
    spectrum = np.abs(np.fft.rfft(x * np.hanning(x.size), pad))
    frequency = np.fft.rfftfreq(pad, time[1] - time[0])
    assert frequency[np.argmax(spectrum[1:]) + 1] == pytest.approx(rotary_hz, rel=0.03)
    amplitude = np.linalg.norm(lateral, axis=1)
    assert amplitude.mean() > 1e-4
    control = _rotating_bha([], end_time=4.0)
    assert np.max(np.linalg.norm(control["bit_lateral"], axis=1)) < 1e-3 * amplitude.mean()


def _first_mode_vibration(axial_ratio=0.0, fluid_axial=0.0, periods=10):
    """A 1000 m string (top clamped, no gravity) started at rest in the shape of its first
    axial mode, u(x) = A sin(pi x / 2L) with A = 5 mm; returns time, top reaction, period and
    the string's mass per length."""
    length = 1000.0
    g = planar_geometry([UniformSection(length)], 25.0)
    model = BeamStringModel(g, wall_contact=False, top_axial="fixed", top_rotation="fixed",
                            gravity=0.0,
                            damping=BeamDamping(axial_ratio=axial_ratio, torsional_ratio=0.0,
                                                bending_ratio=0.0, fluid_axial=fluid_axial),
                            section_damping=True)
    _, system = build(model)
    mbs = system.mbs
    q0 = model.initial_coordinates().reshape(-1, 6)
    md = np.asarray(g.node_md, dtype=float)
    q0[:, :3] += 5e-3 * np.sin(0.5 * np.pi * md / length)[:, None] * model.tangent0
    for i, node in enumerate(system.nodes):
        mbs.SetNodeParameter(node, "initialCoordinates", list(q0[i]))
    mbs.Assemble()
    period = 4.0 * length / np.sqrt(g.axial_stiffness[0] / g.linear_mass[0])
    # rho_inf = 1: generalized-alpha is then the trapezoidal rule, without numerical damping
    run = run_dynamic(system, periods * period, period / 200.0, spectral_radius=1.0,
                      tolerance=1e-8, absolute_tolerance=1e-2, modified_newton=False)
    data = run.arrays()
    return data["time"], data["hook_load"], period, float(g.linear_mass[0])


def _swing(time, hook, start, stop):
    window = (time >= start) & (time < stop)
    return float(np.ptp(hook[window]))


def _decay(time, hook, period):
    return _swing(time, hook, 9.0 * period, 10.0 * period) / _swing(time, hook, 0.0, period)


def test_only_damping_removes_energy_from_the_beam_string():
    """Check 3 for the beam, on the first axial mode (a single mode: its amplitude measures its
    energy): undamped, the swing of the top reaction after 9 periods equals the first one
    within 1 %; with fluid axial drag ``d`` (mass-proportional damping, modal ratio
    ``zeta = d / (2 m' omega_1)``) it has decayed by nine logarithmic decrements
    ``2 pi zeta / sqrt(1 - zeta^2)`` (e.g. Rao, Mechanical Vibrations, sec. 2.6), within 5 %."""
    time, hook, period, mass = _first_mode_vibration()
    assert _swing(time, hook, 0.0, period) > 1e3  # N: the string vibrates
    assert _decay(time, hook, period) == pytest.approx(1.0, abs=0.01)
    zeta = 0.02
    omega = 2.0 * np.pi / period
    time, hook, period, _ = _first_mode_vibration(fluid_axial=2.0 * zeta * mass * omega)
    decrement = 2.0 * np.pi * zeta / np.sqrt(1.0 - zeta * zeta)
    assert _decay(time, hook, period) == pytest.approx(np.exp(-9.0 * decrement), rel=0.05)


def test_section_damping_decays_the_first_axial_mode():
    """Stiffness-proportional section damping (exudrill.string.section_damping; Exudyn's own
    section damping matrix is ignored by exudyn 1.13.6) with a 2 % ratio at the first axial
    mode decays it by nine logarithmic decrements over nine periods, within 5 %."""
    zeta = 0.02
    time, hook, period, _ = _first_mode_vibration(axial_ratio=zeta)
    decrement = 2.0 * np.pi * zeta / np.sqrt(1.0 - zeta * zeta)
    assert _decay(time, hook, period) == pytest.approx(np.exp(-9.0 * decrement), rel=0.05)

"""Speed of the 3-D beam string: real-time factor against element count and the cost split.

Case (EXUDYN_NOTES' test case): the bundled 3-D well ``friction_test_3d`` (vertical to 500 m,
build and turn to 60 deg / 90 deg azimuth, hold to 3000 m) with its string (PDC bit, near-bit
stabiliser, 6 1/2" collars, 5" HWDP and 19.5 lb/ft drill pipe), mud 1.2 sg, wall contact with
the friction ellipse at every node, the string hanging on the drill line off bottom, the top
drive ramping to 60 rpm in 2 s (the bit sticks until ~4.5 s, then stick-slip up to ~110 rpm).
The static equilibrium (pseudo-transient continuation) is the start; generalized-alpha with
the settings of :func:`exudrill.string.beam.dynamic_settings` integrates it (rho_inf = 0.6,
one Jacobian per step, Newton tolerance 1e-3 / 10 N, sparse LU with the pattern reused).

Tables:

1. speed: elements, coordinates, step, CPU and wall seconds of ``SolveDynamic``, real-time
   factors (simulated / CPU seconds: the cost on one core, which the other jobs of a shared
   machine inflate far less than the wall time; and simulated / wall seconds), Newton
   iterations and Jacobians per step, the bit speed at the end;
2. cost split in % of Exudyn's own timers (``show.computationTime``): the Python force
   function and Jacobian, Exudyn's beam residuals (ODE2 right-hand side without the Python
   part), beam Jacobians, mass matrix (recomputed for every residual: the geometrically exact
   beam does not declare a constant mass matrix), factorisation + back substitution, the step
   hooks (pre/post step: rotation wrapping, sensors), the rest;
3. growth of the CPU cost per simulated second with the element count, ``cost ~ N^p``, by a
   least-squares fit over the element counts of each step;
4. accuracy: bit speed against a reference of the largest element count at 1.25 ms with tight
   tolerances: max deviation over the first 90 % of the run (stick, break-away, the slip to
   ~110 rpm and its decay), RMS and max over the whole run.  The last second (the bit slowing
   into the next stick, with high-frequency torsional content) is not converged even at
   1.25 ms: two 1.25 ms references with different Newton policies differ there by ~1.5 rpm
   (and by 0.02 rpm before), so the whole-run maximum measures that, not the step.

Run:  python benchmarks/bench_beam.py [--quick] [--elements 50 100 300] [--steps 0.01 0.02]
      [--time 10] [--no-reference] [--reference-step 0.00125] [--no-section-damping]
      [--body-contact]
Timings on a shared machine vary by +-20 %; reproduce before relying on a figure.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import os
import time

import numpy as np

from exudrill.paths import bundled
from exudrill.string.beam import (
    BeamDamping,
    BeamStringModel,
    build,
    dynamic_settings,
    run_dynamic,
    solve_static,
)
from exudrill.string.discretise import discretise
from exudrill.string.drillstring import load_string
from exudrill.string.lumped import FluidField
from exudrill.wellbore import bundled_well

RPM = 2.0 * np.pi / 60.0


def speed_ramp(t):
    """Top-drive set-point: 0 -> 60 rpm in 2 s [rad/s]."""
    return 60.0 * RPM * min(t / 2.0, 1.0)


def geometry(elements):
    well = bundled_well("friction_test_3d")
    string = load_string(bundled("models", "strings", "friction_test_3d.yaml"), well=well)
    return discretise(well, string, max_element_length=well.depth / elements)


#: Exudyn timer fields of the cost split (seconds, from ``show.computationTime``).
_TIMERS = ("ODE2RHS", "totalJacobian", "massMatrix", "factorization", "newtonIncrement",
           "python", "total")


#: Model switches of the runs (``--no-section-damping``, ``--body-contact``).
MODEL_OPTIONS = {"section_damping": True, "body_contact": False}  # the facade defaults


def run_case(elements, end_time, step, **settings):
    """One run from the static equilibrium; ``settings`` go to ``dynamic_settings``."""
    g = geometry(elements)
    model = BeamStringModel(g, fluid=FluidField(g.node_count, 1200.0),
                            damping=BeamDamping(fluid_lateral=50.0), **MODEL_OPTIONS)
    _, system = build(model)
    start = time.perf_counter()
    solve_static(system)
    static_time = time.perf_counter() - start
    ss = dynamic_settings(end_time, step, **settings)
    ss.show.computationTime = True  # Exudyn's own cost split (it prints it: silenced below)
    cpu = time.process_time()
    with contextlib.redirect_stdout(io.StringIO()):
        run = run_dynamic(system, end_time, step, speed_schedule=speed_ramp, settings=ss)
    cpu = time.process_time() - cpu
    solver = system.mbs.sys["dynamicSolver"]
    timers = {name: float(getattr(solver.timer, name)) for name in _TIMERS}
    data = run.arrays()
    steps = max(int(solver.it.currentStepIndex), 1)
    return {
        "elements": g.element_count, "dof": 6 * g.node_count, "step": step,
        "wall": run.wall_time, "cpu": cpu, "rtf": end_time / cpu,
        "rtf_wall": end_time / run.wall_time, "load": os.getloadavg()[0],
        "force": run.force_time, "force_calls": run.force_calls,
        "jacobian": run.jacobian_time, "jacobian_calls": run.jacobian_calls,
        "newton_per_step": solver.it.newtonStepsCount / steps,
        "jacobians_per_step": solver.it.newtonJacobiCount / steps,
        "timers": timers, "static": static_time,
        "bit_rpm": data["bit_speed"][-1] / RPM, "torque": data["surface_torque"][-1],
        "time": data["time"], "bit_speed": data["bit_speed"],
    }


def print_speed_table(rows, end_time):
    print(f"\nBeam string, friction_test_3d, 60 rpm off bottom, {end_time:g} s simulated "
          f"(load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores)")
    print(f"{'elements':>8} {'dof':>5} {'dt ms':>6} {'CPU s':>6} {'wall s':>6} {'RTF':>5} "
          f"{'RTF wall':>8} {'Newton/step':>11} {'Jac/step':>8} {'load':>5} {'static s':>8} "
          f"{'bit rpm':>8}")
    for r in rows:
        print(f"{r['elements']:>8d} {r['dof']:>5d} {1e3 * r['step']:>6.1f} {r['cpu']:>6.2f} "
              f"{r['wall']:>6.2f} {r['rtf']:>5.2f} {r['rtf_wall']:>8.2f} "
              f"{r['newton_per_step']:>11.2f} {r['jacobians_per_step']:>8.2f} "
              f"{r['load']:>5.2f} {r['static']:>8.2f} {r['bit_rpm']:>8.2f}")


def cost_split(r):
    """Shares [%] of the wall time of ``SolveDynamic`` by Exudyn's timers and ours."""
    t = r["timers"]
    total = max(t["total"], 1e-12)
    parts = {
        "Python force": r["force"],
        "Python Jacobian": r["jacobian"],
        "beam residuals": t["ODE2RHS"] - r["force"],
        "beam Jacobians": t["totalJacobian"] - r["jacobian"],
        "mass matrix": t["massMatrix"],
        "LU + solve": t["factorization"] + t["newtonIncrement"],
        "step hooks": t["python"],
    }
    parts["rest"] = total - sum(parts.values())
    return {name: 100.0 * value / total for name, value in parts.items()}


def print_cost_split(rows):
    names = list(cost_split(rows[0]))
    print("\nCost split [% of SolveDynamic] (Exudyn timers; Python force and Jacobian "
          "timed in the user functions)")
    print(f"{'elements':>8} {'dt ms':>6} " + " ".join(f"{n:>{max(len(n), 6)}}" for n in names)
          + f" {'force ms/call':>13} {'Jac ms/call':>11}")
    for r in rows:
        split = cost_split(r)
        print(f"{r['elements']:>8d} {1e3 * r['step']:>6.1f} "
              + " ".join(f"{split[n]:>{max(len(n), 6)}.1f}" for n in names)
              + f" {1e3 * r['force'] / max(r['force_calls'], 1):>13.3f}"
              f" {1e3 * r['jacobian'] / max(r['jacobian_calls'], 1):>11.3f}")


def growth_exponents(rows, end_time):
    """``p`` of ``CPU seconds per simulated second ~ N^p`` for each step (least squares)."""
    out = {}
    for step in sorted({r["step"] for r in rows}):
        sel = [r for r in rows if r["step"] == step]
        if len({r["elements"] for r in sel}) < 2:
            continue
        n = np.log([r["elements"] for r in sel])
        cost = np.log([r["cpu"] / end_time for r in sel])
        out[step] = float(np.polyfit(n, cost, 1)[0])
    return out


def bit_speed_errors(run, reference, settled=0.9):
    """Bit-speed deviation [rpm]: max over the first ``settled`` share of the run, RMS and max
    over all of it."""
    ref = np.interp(run["time"], reference["time"], reference["bit_speed"])
    error = np.abs(run["bit_speed"] - ref) / RPM
    early = run["time"] <= settled * run["time"][-1]
    return (float(np.max(error[early])), float(np.sqrt(np.mean(error**2))),
            float(np.max(error)))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="3 s simulated, 50/100 elements")
    parser.add_argument("--elements", type=int, nargs="+", default=None)
    parser.add_argument("--time", type=float, default=None, help="simulated seconds")
    parser.add_argument("--steps", type=float, nargs="+", default=[0.01, 0.02],
                        help="time steps [s]")
    parser.add_argument("--accuracy-steps", type=float, nargs="*",
                        default=[0.01, 0.02, 0.03, 0.04],
                        help="steps [s] of the accuracy table (largest element count)")
    parser.add_argument("--reference-step", type=float, default=1.25e-3)
    parser.add_argument("--no-reference", action="store_true",
                        help="skip the reference run and the accuracy table")
    parser.add_argument("--no-section-damping", action="store_true",
                        help="leave out the strain-rate section damping (on by default, as in "
                        "the Simulation facade)")
    parser.add_argument("--body-contact", action="store_true",
                        help="add the pipe-body contact at the element mid-points")
    args = parser.parse_args(argv)
    MODEL_OPTIONS.update(section_damping=not args.no_section_damping,
                         body_contact=args.body_contact)
    print(f"model options: {MODEL_OPTIONS}")
    end_time = args.time or (3.0 if args.quick else 10.0)
    elements = args.elements or ([50, 100] if args.quick else [50, 100, 300])
    rows = [run_case(n, end_time, step) for n in elements for step in args.steps]
    print_speed_table(rows, end_time)
    print_cost_split(rows)
    exponents = growth_exponents(rows, end_time)
    if exponents:
        print("\nGrowth of the CPU cost with the element count: "
              + ", ".join(f"dt {1e3 * k:g} ms: N^{v:.2f}" for k, v in exponents.items()))
    if args.no_reference:
        return
    largest = max(elements)
    reference = run_case(largest, end_time, args.reference_step, tolerance=1e-7,
                         absolute_tolerance=1e-2, jacobian_every_step=False)
    runs = {r["step"]: r for r in rows if r["elements"] == reference["elements"]}
    for step in args.accuracy_steps:
        if step not in runs:
            runs[step] = run_case(largest, end_time, step)
    print(f"\nAccuracy: bit speed against {reference['elements']} elements, dt = "
          f"{1e3 * args.reference_step:g} ms, tolerance 1e-7 / 0.01 N (reference CPU "
          f"{reference['cpu']:.1f} s); bit speed up to {np.max(reference['bit_speed']) / RPM:.0f}"
          f" rpm")
    settled = 0.9 * end_time
    print(f"{'dt ms':>6} {'RTF':>5} {f'max |d rpm| t<{settled:g} s':>20} {'RMS rpm':>8} "
          f"{'max |d rpm|':>11} {'end rpm':>8} {'reference':>9}")
    for step in sorted(runs):
        r = runs[step]
        early, rms, worst = bit_speed_errors(r, reference)
        print(f"{1e3 * step:>6.1f} {r['rtf']:>5.2f} {early:>20.3f} {rms:>8.3f} {worst:>11.3f} "
              f"{r['bit_rpm']:>8.2f} {reference['bit_rpm']:>9.2f}")


if __name__ == "__main__":
    main()

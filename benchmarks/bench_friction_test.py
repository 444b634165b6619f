"""Benchmark: the seed's friction-test experiment end to end, coupled string and hydraulics.

Runs ``models/scenarios/friction_test.yaml`` exactly as ``exudrill run`` does (300 s simulated,
154 string nodes, 310 hydraulic cells, explicit coupling) on one core and reports

* the real-time factor (simulated time / wall time) of the simulation, best of ``--repeat``,
  and its CPU time (the machine may be shared: CPU time is the steadier number);
* the cost split: Exudyn solver (C++ Newton, assembly, sparse solves) and the simulation's own
  per-step hooks, the string model's force and Jacobian user functions, the hydraulics steps,
  and the coupling (fluid loads, load interpolation, recording of the hydraulics);
* with ``--profile``: a cProfile run that separates the Exudyn C++ time from the simulation's
  Python hooks (profiling slows the Python parts by about a third);
* the time to write the output folder (NetCDF, CSV, plots, summary) as the CLI does;
* with ``--convergence``: the coupling-step study of docs/coupling.md (coupling steps 1.6,
  0.8, 0.4, 0.2 s against 0.1 s: WOB, hook load, bit pressure force, bottom-hole pressure).

* with ``--string-model beam``: the same on the 3-D beam string; with ``--compare-models``
  the experiment's analysis (friction factors, hook loads, torques) of both string models.

Usage: python benchmarks/bench_friction_test.py [--repeat 3] [--profile] [--convergence]
       [--quick] [--core 0] [--string-model beam] [--compare-models]
Target (issue 5): at least 20x faster than real time on one core.
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse  # noqa: E402
import cProfile  # noqa: E402
import io  # noqa: E402
import pstats  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from dataclasses import replace  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

from exudrill.case import load_case  # noqa: E402
from exudrill.coupling import CoupledSimulation, CouplingOptions  # noqa: E402
from exudrill.paths import data_root  # noqa: E402

CASE = data_root() / "models" / "scenarios" / "friction_test.yaml"
COMPARED = ("wob", "hook_load", "bit_pressure_force", "bottomhole_pressure")


def build(quick=False, coupling_step=None, string_model="lumped"):
    case = load_case(CASE)
    case = replace(case, options=replace(case.options, string_model=string_model))
    coupling = None
    if coupling_step is not None:
        case = replace(case, options=replace(case.options, coupling_step=coupling_step))
        coupling = CouplingOptions(scheme=case.options.coupling, step=coupling_step)
    return CoupledSimulation.from_case(case, quick=quick, coupling=coupling)


def timed_run(quick, string_model="lumped"):
    run = build(quick, string_model=string_model)
    cpu = time.process_time()
    started = time.perf_counter()
    results = run.run(measure_costs=True)
    wall = time.perf_counter() - started
    cpu = time.process_time() - cpu
    return run, results, wall, cpu


def write_outputs(run, results):
    from exudrill.cli_run import _write
    from exudrill.experiments import ExperimentContext
    from exudrill.output import OutputFolder

    with tempfile.TemporaryDirectory() as tmp:
        started = time.perf_counter()
        with OutputFolder(Path(tmp) / "out") as folder:
            _write(folder.path, results, ExperimentContext.from_run(run), run)
        return time.perf_counter() - started


def profile(quick):
    run = build(quick)
    profiler = cProfile.Profile()
    profiler.enable()
    run.run()
    profiler.disable()
    stats = pstats.Stats(profiler, stream=io.StringIO())
    total, cpp, hooks = stats.total_tt, 0.0, 0.0
    for (filename, _, function), (_, _, own, cumulative, _) in stats.stats.items():
        if "SolveSystem" in function:
            cpp += own          # C++ time of the solver itself, without the Python callbacks
        if filename.endswith("simulation.py") and function in ("pre_step", "post_step"):
            hooks += cumulative  # the simulation's hooks, with the coupler's inside them
    buffer = io.StringIO()
    pstats.Stats(profiler, stream=buffer).sort_stats("tottime").print_stats(12)
    return total, cpp, hooks, buffer.getvalue()


def convergence(quick, steps=(1.6, 0.8, 0.4, 0.2), reference=0.1):
    finest = build(quick, reference).run()
    print(f"reference: coupling step {reference:g} s")
    print(f"{'step [s]':>9} " + " ".join(f"{name + ' err':>24}" for name in COMPARED))
    rows = []
    for step in steps:
        results = build(quick, step).run()
        errors = []
        for name in COMPARED:
            a = results[name]
            b = np.interp(results.time, finest.time, finest[name])
            scale = max(np.max(np.abs(b)) - np.min(b), 1e-12)
            errors.append(float(np.max(np.abs(a - b)) / scale))
        rows.append((step, errors))
        print(f"{step:9.3g} " + " ".join(f"{e:24.3e}" for e in errors))
    return rows


#: Key numbers of the experiment's analysis compared between the string models.
KEY_NUMBERS = ("bit_start_delay", "bit_peak_speed_rpm", "wob_at_block_stop", "drilled",
               "held_surface_torque", "surface_torque_after_pick_up", "unwound_fraction")


def compare_models(quick):
    """The experiment's analysis with the lumped and the 3-D beam string (docs/experiments.md)."""
    from exudrill.experiments import ExperimentContext, experiment_for

    analysis, speed = {}, {}
    for model in ("lumped", "beam"):
        run, results, wall, cpu = timed_run(quick, model)
        analysis[model] = experiment_for("friction_test").analyse(
            results, ExperimentContext.from_run(run))
        speed[model] = (results.metadata["simulated_time"] / wall,
                        results.metadata["simulated_time"] / cpu)
    print(f"\n{'':32s} {'lumped':>12s} {'beam':>12s} {'beam/lumped':>12s}")
    print(f"{'real-time factor (wall, CPU)':32s} "
          + " ".join(f"{speed[m][0]:5.1f},{speed[m][1]:5.1f}" for m in ("lumped", "beam")))
    rows = [(key, analysis["lumped"][key], analysis["beam"][key]) for key in KEY_NUMBERS]
    for mode, values in analysis["lumped"]["calibration"].items():
        beam = analysis["beam"]["calibration"][mode]
        rows.append((f"{mode}: hook load [N]", values["hook_load"], beam["hook_load"]))
        if "surface_torque" in values:
            rows.append((f"{mode}: torque [N m]", values["surface_torque"],
                         beam["surface_torque"]))
        rows.append((f"{mode}: friction factor (input {values['input_factor']:g})",
                     values["factor"], beam["factor"]))
    for name, lumped, beam in rows:
        print(f"{name:32s} {lumped:12.5g} {beam:12.5g} {beam / lumped:12.4f}")
    return analysis


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=1)
    parser.add_argument("--profile", action="store_true")
    parser.add_argument("--convergence", action="store_true")
    parser.add_argument("--quick", action="store_true", help="the CI-size version")
    parser.add_argument("--core", type=int, default=None, help="pin the process to one core")
    parser.add_argument("--string-model", choices=("lumped", "beam"), default="lumped")
    parser.add_argument("--compare-models", action="store_true",
                        help="also run the experiment with both string models and compare "
                        "its analysis (friction factors, hook loads, torques)")
    args = parser.parse_args(argv)
    if args.core is not None and hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {args.core})
    best = None
    for _ in range(max(args.repeat, 1)):
        run, results, wall, cpu = timed_run(args.quick, args.string_model)
        if best is None or wall < best[2]:
            best = (run, results, wall, cpu)
    run, results, wall, cpu = best
    meta = results.metadata
    simulated = meta["simulated_time"]
    nodes = run.simulation.geometry.node_count
    cells = run.hydraulics.path.cell_count
    print(f"friction test: {simulated:g} s simulated, {nodes} string nodes, {cells} hydraulic "
          f"cells, solver step {run.simulation.options.step:g} s, coupling step "
          f"{run.options.step:g} s ({meta['hydraulic_steps']} hydraulics steps)")
    print(f"wall {wall:.2f} s -> {simulated / wall:.1f}x real time; CPU {cpu:.2f} s -> "
          f"{simulated / cpu:.1f}x")
    split = meta["cost_split"]
    for key in ("exudyn_and_simulation_hooks", "user_functions", "hydraulics", "coupling"):
        print(f"  {key:30s} {split[key]:7.2f} s  {100 * split[key] / split['wall']:5.1f} %")
    print("  coupling detail: " + ", ".join(f"{k} {v:.2f} s"
                                           for k, v in meta["coupling_timings"].items()
                                           if k != "hydraulics"))
    print(f"max hydraulic mass error {meta['max_hydraulic_mass_error']:.2e}; "
          f"Courant number {meta['courant']['number']:.3f}")
    print(f"writing the output folder (NetCDF, CSV, plots, summary): "
          f"{write_outputs(run, results):.2f} s")
    if args.profile:
        total, cpp, hooks, table = profile(args.quick)
        print(f"cProfile: total {total:.2f} s; Exudyn C++ (SolveSystem itself) {cpp:.2f} s; "
              f"simulation pre/post-step hooks incl. the coupler's {hooks:.2f} s")
        print(table)
    if args.convergence:
        convergence(args.quick)
    if args.compare_models:
        compare_models(args.quick)


if __name__ == "__main__":
    main()

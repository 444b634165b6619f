"""``exudrill run`` end to end: the result folder, progress and summary, Ctrl-C, bad input."""

import json
import os
import re
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from exudrill.cli import main
from exudrill.paths import data_root
from exudrill.results import load_results

ROOT = data_root()
FRICTION_TEST = ROOT / "models" / "scenarios" / "friction_test.yaml"


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    """The README's first command in its quick (CI) form: the bundled friction test."""
    out = tmp_path_factory.mktemp("run") / "friction_test"
    started = time.perf_counter()
    code = main(["run", str(FRICTION_TEST), "--out", str(out), "--quick"])
    return code, out, time.perf_counter() - started


def test_quick_friction_test_writes_a_complete_result_folder(quick_run, capsys):
    code, out, _ = quick_run
    assert code == 0
    assert {p.name for p in out.iterdir()} == {"results.nc", "timeseries.csv", "plots",
                                               "summary.json", "summary.txt"}
    results = load_results(out / "results.nc")
    assert results.completed and results.time[-1] == pytest.approx(300.0)
    for name in ("hook_load", "wob", "standpipe_pressure", "bit_pressure_force", "ecd"):
        assert name in results.series
    for name in ("tension", "torque", "pressure", "annulus_density", "flow_rate"):
        assert results[name].shape == (results.time.size, results.profile_md[name].size)
    header = (out / "timeseries.csv").read_text().splitlines()[0]
    assert header.startswith("time[s],hook_load[N],")
    summary = json.loads((out / "summary.json").read_text())
    assert summary["completed"] is True and summary["coupling"] == "explicit"
    assert summary["real_time_factor"] > 1.0
    assert set(summary["cost_split"]) >= {"user_functions", "hydraulics", "coupling",
                                          "exudyn_and_simulation_hooks"}
    experiment = summary["experiment"]
    assert experiment["name"] == "friction_test"
    assert experiment["calibration"]["pick_up"]["factor"] == pytest.approx(0.30, rel=0.15)
    plots = {p.name for p in (out / "plots").iterdir()}
    assert {"friction_test_figures_7_12.png", "friction_test_broomstick.png",
            "mechanics.png", "hydraulics.png"} <= plots
    assert set(summary["plots"]) == {f"plots/{name}" for name in plots}
    assert "calibration:" in (out / "summary.txt").read_text()


def test_progress_bar_and_last_line(tmp_path, capsys):
    out = tmp_path / "out"
    case = write_short_case(tmp_path, "steps:\n  - {action: pump, flow: 1000 L/min, ramp: 2 s}\n"
                                      "  - {action: rest, until: 6 s}\n")
    assert main(["run", str(case), "--out", str(out)]) == 0
    captured = capsys.readouterr()
    assert "simulating" in captured.err and "100%" in captured.err
    last = captured.out.strip().splitlines()[-1]
    match = re.fullmatch(r"simulated (\d+\.\d) s in (\d+\.\d) s wall time: (\d+\.\d)x real time",
                         last)
    assert match and float(match.group(1)) == pytest.approx(6.0)
    # an existing folder is kept unless --force is given, checked before anything runs
    assert main(["run", str(case), "--out", str(out)]) == 2
    assert "output folder exists; use --force" in capsys.readouterr().err
    assert main(["run", str(case), "--out", str(out), "--force", "--no-progress"]) == 0


def test_a_beam_string_case_runs_end_to_end(tmp_path, capsys):
    """``options.string_model: beam`` through the CLI: the result folder, the beam's lateral
    profiles and a cost split that times the beam's own user functions."""
    case = write_short_case(tmp_path, "steps:\n  - {action: pump, flow: 1000 L/min, ramp: 1 s}\n"
                                      "  - {action: rotate, speed: 60 rpm, ramp: 2 s, at: 0 s}\n"
                                      "  - {action: rest, until: 3 s}\n",
                            ", string_model: beam", element_length="30 m", step="20 ms")
    out = tmp_path / "out"
    assert main(["run", str(case), "--out", str(out), "--no-progress"]) == 0
    results = load_results(out / "results.nc")
    assert results.completed and results.metadata["string_model"] == "beam"
    assert results["lateral_displacement"].shape[0] == results.time.size
    assert results["surface_rpm"][-1] == pytest.approx(2.0 * np.pi, rel=0.05)  # 60 rpm in SI
    split = json.loads((out / "summary.json").read_text())["cost_split"]
    assert 0.0 < split["user_functions"] < split["wall"]


def write_short_case(folder, steps, options="", element_length="100 m", step="50 ms"):
    """A case on a 1200 m vertical well with the bundled string and mud."""
    md = np.arange(0.0, 1200.0 + 1e-9, 100.0)
    (folder / "short.csv").write_text("md[m],inc[deg],azi[deg]\n" + "\n".join(
        f"{m:.1f},0.0,0.0" for m in md) + "\n")
    (folder / "short.yaml").write_text(
        "name: short\nsurvey:\n  file: short.csv\nsections:\n"
        "  - {name: open hole, kind: open, bottom: 1200 m, diameter: 8.5 in, friction: 0.3}\n"
        "temperature: {surface: 15 degC, gradient: 3 degC/100m}\n")
    path = folder / "case.yaml"
    path.write_text(
        f"name: short_case\nwell: {folder / 'short.yaml'}\n"
        f"string: {ROOT / 'models/strings/friction_test_3d.yaml'}\n"
        f"mud: {ROOT / 'models/muds/wbm_1200.yaml'}\n"
        f"options: {{output_interval: 0.5 s, element_length: {element_length}, "
        f"solver_step: {step}, "
        f"coupling_step: 1 s, bit_off_bottom: 10 m{options}}}\n" + steps)
    return path


@pytest.mark.parametrize("steps, options, expected", [
    ("  - {action: spin, speed: 60 rpm}\n", "",
     r"steps\[0\]\.action: expected one of drill, hoist, lower, pump, rest, rotate, stop, "
     r"stop_pump, stop_rotation, tank; got 'spin'"),
    ("  - {action: rotate, speed: 60 kg}\n", "", r"steps\[0\]\.speed: .*60 kg"),
    ("  - {action: tank, select: 3}\n", "", r"steps\[0\]\.select: expected tank 1 or 2, got 3"),
    ("  - {action: hoist, distance: 3 m, duration: 5 s, target: 2}\n", "",
     r"steps\[0\]: unknown key\(s\) target; valid keys here: action, at, distance, duration, "
     r"ramp, speed, to, until"),
    ("  - {action: lower, distance: 20 m, duration: 20 s, ramp: 2 s}\n", "",
     r"steps\[0\].*past the bottom of the well"),
    ("  - {action: hoist, distance: 40 m, duration: 40 s, ramp: 2 s}\n", "",
     r"steps\[0\].*the string would come off the rig"),
    ("  - {action: pump, flow: 2000 L/min, ramp: 1 s}\n  - {action: rest, until: 20 s}\n",
     ", coupling_step: 10 s", r"options\.coupling_step: .*exceeds the hydraulic CFL limit"),
])
def test_bad_input_is_rejected_before_the_run(tmp_path, capsys, steps, options, expected):
    case = write_short_case(tmp_path, "steps:\n" + steps, options)
    out = tmp_path / "out"
    assert main(["run", str(case), "--out", str(out), "--no-progress"]) == 2
    message = capsys.readouterr().err.strip()
    assert message.startswith("exudrill: error: ") and "\n" not in message
    assert str(case) in message and re.search(expected, message), message
    assert not out.exists() and not list(tmp_path.glob(".out.*"))


def test_ctrl_c_leaves_a_valid_partial_result(tmp_path):
    case = write_short_case(tmp_path, "steps:\n  - {action: pump, flow: 1000 L/min, ramp: 2 s}\n"
                                      "  - {action: rest, until: 2000 s}\n")
    out = tmp_path / "out"
    process = subprocess.Popen(
        [sys.executable, "-m", "exudrill.cli", "run", str(case), "--out", str(out),
         "--no-progress"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        env={**os.environ, "MPLBACKEND": "Agg"})
    header = process.stderr.readline()          # printed just before the solver starts
    assert header.startswith("exudrill run: short_case")
    time.sleep(2.0)
    process.send_signal(signal.SIGINT)
    stdout, stderr = process.communicate(timeout=120)
    assert process.returncode == 130, stderr
    assert "interrupted by the user (Ctrl-C); partial results written" in stderr
    assert stdout.strip().splitlines()[-1].startswith("simulated ")
    results = load_results(out / "results.nc")
    assert not results.completed and 0.0 < results.time[-1] < 2000.0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["completed"] is False and "interrupted" in summary["message"]
    assert (out / "plots" / "mechanics.png").is_file()

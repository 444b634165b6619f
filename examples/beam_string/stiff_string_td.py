"""Stiff-string torque and drag on the 3-D friction-test well, with a 3-D picture of the string.

The bundled well ``friction_test_3d`` (vertical to 500 m, build and turn to 60 deg, 3000 m)
with its string, bit 10 m off bottom, 1.2 sg mud.  For pick-up, slack-off and rotating off
bottom it solves the stiff string (:func:`exudrill.stiff_string.stiff_string`: the drill
string as Exudyn geometrically exact beams in wall contact, bending from the well's
curvature included) and the soft string (:func:`exudrill.torque_drag.soft_string`), prints
hook loads and torques side by side, and writes to the output folder

* ``side_force.png``: wall load per length along md, stiff against soft string;
* ``string.glb`` (any 3-D viewer, e.g. https://gltf-viewer.donmccurdy.com) and
  ``string.png``: the pick-up state in its borehole, radii and lateral offsets magnified 50×,
  the string coloured by side force (:mod:`exudrill.viz3d`); ``string_build.glb`` /
  ``string_build.png``: a close-up of 450-750 m (kick-off and build), magnified 20×.

Run: ``python examples/beam_string/stiff_string_td.py [--out DIR] [--element 30]``
(about 10 s on one core with 30 m elements).  docs/beam_string.md explains the model and its
checks.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # headless: the example writes files only
import matplotlib.pyplot as plt  # noqa: E402

from exudrill.paths import bundled  # noqa: E402
from exudrill.stiff_string import stiff_string  # noqa: E402
from exudrill.string.discretise import discretise  # noqa: E402
from exudrill.string.drillstring import load_string  # noqa: E402
from exudrill.torque_drag import soft_string  # noqa: E402
from exudrill.viz3d import beam_string_picture, export_scene, render_png  # noqa: E402
from exudrill.wellbore import bundled_well  # noqa: E402

MUD = 1200.0  # kg/m^3
MODES = ("pick_up", "slack_off", "rotating_off_bottom")


def geometry(element_length: float = 30.0):
    """The friction-test well and string, bit 10 m off bottom, elements <= ``element_length``."""
    well = bundled_well("friction_test_3d")
    bit_md = well.depth - 10.0
    string = load_string(bundled("models", "strings", "friction_test_3d.yaml"), well=well,
                         bit_md=bit_md)
    return discretise(well, string, bit_md, max_element_length=element_length)


def compare(g):
    """``{mode: (stiff, soft)}`` results of the three modes."""
    return {mode: (stiff_string(g, mode, mud_density_outside=MUD),
                   soft_string(g, mode, mud_density_outside=MUD)) for mode in MODES}


def side_force_plot(results, path: Path) -> Path:
    stiff, soft = results["pick_up"]
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.plot(stiff.node_md, stiff.side_force_per_length * 1e-3, label="stiff string (beam)")
    md_mid = 0.5 * (soft.node_md[:-1] + soft.node_md[1:])
    ax.step(md_mid, soft.side_force_per_length * 1e-3, where="mid", label="soft string")
    ax.set_xlabel("measured depth [m]")
    ax.set_ylabel("wall load [kN/m]")
    ax.set_title("pick-up: wall load per length along the string")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("results") / "stiff_string_td")
    parser.add_argument("--element", type=float, default=30.0,
                        help="largest element length [m] (the beam takes up to 30 m)")
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    g = geometry(args.element)
    results = compare(g)
    print(f"{'mode':22s} {'hook stiff':>11s} {'hook soft':>11s} {'ratio':>7s} "
          f"{'torque stiff':>13s} {'torque soft':>12s}")
    for mode, (stiff, soft) in results.items():
        print(f"{mode:22s} {stiff.hook_load * 1e-3:9.1f}kN {soft.hook_load * 1e-3:9.1f}kN "
              f"{stiff.hook_load / soft.hook_load:7.4f} {stiff.surface_torque * 1e-3:9.2f}kN m "
              f"{soft.surface_torque * 1e-3:8.2f}kN m")
    written = [side_force_plot(results, args.out / "side_force.png")]
    system = results["pick_up"][0].system
    picture = beam_string_picture(system, radial_scale=50.0)
    written.append(export_scene(picture, args.out / "string.glb"))
    written.append(render_png(picture, args.out / "string.png"))
    # the kick-off and build, where the string moves from the low side of the hole
    close_up = beam_string_picture(system, radial_scale=20.0, md_range=(450.0, 750.0))
    written.append(export_scene(close_up, args.out / "string_build.glb"))
    written.append(render_png(close_up, args.out / "string_build.png"))
    for path in written:
        print(f"wrote {path}")
    return results


if __name__ == "__main__":
    main()

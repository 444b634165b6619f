"""examples/beam_string: stiff- against soft-string torque and drag, and the 3-D picture files."""

import pytest
import trimesh


@pytest.fixture(scope="module")
def example(load_example):
    return load_example("beam_string/stiff_string_td.py")


def test_example_writes_the_pictures_and_agrees_with_the_soft_string(example, tmp_path,
                                                                     capsys):
    """In this smooth well (3 deg/30 m) the stiff-string hook loads are within 2 % and the
    off-bottom torque within 5 % of the soft string's (docs/beam_string.md sec. 4: within
    0.6 % and 2.1 % on this well); every file is written and the meshes load."""
    results = example.main(["--out", str(tmp_path)])
    for mode in ("pick_up", "slack_off", "rotating_off_bottom"):
        stiff, soft = results[mode]
        assert abs(stiff.hook_load / soft.hook_load - 1.0) < 0.02, mode
    stiff, soft = results["rotating_off_bottom"]
    assert abs(stiff.surface_torque / soft.surface_torque - 1.0) < 0.05
    for name in ("side_force.png", "string.png", "string_build.png"):
        assert (tmp_path / name).stat().st_size > 10_000, name
    for name in ("string.glb", "string_build.glb"):
        scene = trimesh.load(tmp_path / name)
        assert len(scene.geometry) >= 2  # the string and the translucent borehole
    assert "wrote" in capsys.readouterr().out

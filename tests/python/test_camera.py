# omnisim.Camera: vectorised project / unproject against the C++ program's answers.
import numpy as np
import pytest

import omnisim
from conftest import DATA, ROOT

CAMERAS = ["default_hyperbolic", "sun2004_conical", "gamallo_fisheye", "stuttgart_front"]


def sample_points(n=400, seed=3):
    rng = np.random.default_rng(seed)
    p = rng.normal(size=(n, 3)) * np.array([2.0, 2.0, 1.0])
    p[:5] = 0.0  # the sensor origin: never imaged
    return p


@pytest.mark.parametrize("name", CAMERAS)
def test_project_shapes_dtypes_and_mask(name):
    cam = omnisim.Camera.load(str(ROOT / "cameras" / f"{name}.yaml"))
    pixels, visible = cam.project(sample_points())
    assert pixels.shape == (400, 2) and pixels.dtype == np.float64
    assert visible.shape == (400,) and visible.dtype == np.bool_
    assert np.isfinite(pixels).all()
    assert not visible[:5].any()
    assert visible.sum() >= 5  # the perspective camera sees the least of them (9)
    assert (pixels[~visible] == 0).all()
    w, h = cam.width, cam.height
    assert ((pixels[visible] >= -0.5) & (pixels[visible] <= [w - 0.5, h - 0.5])).all()


@pytest.mark.parametrize("name", CAMERAS)
def test_unproject_round_trip(name):
    cam = omnisim.Camera.load(str(ROOT / "cameras" / f"{name}.yaml"))
    u, v = np.meshgrid(np.arange(0, cam.width, 7.0), np.arange(0, cam.height, 7.0))
    px = np.column_stack([u.ravel(), v.ravel()])
    origins, directions, visible = cam.unproject(px, origins=True)
    assert directions.shape == (len(px), 3) and directions.dtype == np.float64
    assert np.isfinite(directions).all() and np.isfinite(origins).all()
    assert visible.any() and (directions[~visible] == 0).all()
    np.testing.assert_allclose(np.linalg.norm(directions[visible], axis=1), 1.0, atol=1e-12)
    # A point 2 m along each ray is imaged back at its pixel.
    back, seen = cam.project(origins[visible] + 2.0 * directions[visible])
    assert seen.mean() > 0.99
    np.testing.assert_allclose(back[seen], px[visible][seen], atol=1e-6)
    d2, vis2 = cam.unproject(px)
    assert (d2 == directions).all() and (vis2 == visible).all()


def test_project_matches_the_command_line_to_the_printed_digit(omnisim_cli):
    path = ROOT / "cameras" / "default_hyperbolic.yaml"
    cam = omnisim.Camera.load(str(path))
    points = sample_points(60)
    stdin = "".join(f"{x!r} {y!r} {z!r}\n" for x, y, z in points)
    import subprocess
    from conftest import BUILD
    out = subprocess.run([str(BUILD / "omnisim"), "project", str(path), "-"], input=stdin,
                         capture_output=True, text=True, check=True).stdout.splitlines()
    pixels, visible = cam.project(points)
    mine = [f"{u:.9f} {v:.9f}" if ok else "none" for (u, v), ok in zip(pixels, visible)]
    assert mine == out


def test_non_finite_and_bad_shapes():
    cam = omnisim.Camera.load(str(ROOT / "cameras" / "default_hyperbolic.yaml"))
    pixels, visible = cam.project(np.array([[np.nan, 0.0, 1.0], [np.inf, 1.0, 1.0]]))
    assert not visible.any() and (pixels == 0).all()
    with pytest.raises(ValueError, match="N x 3"):
        cam.project(np.zeros((4, 2)))
    with pytest.raises(ValueError, match="N x 2"):
        cam.unproject(np.zeros(2))
    pixels, visible = cam.project(np.zeros((0, 3)))
    assert pixels.shape == (0, 2) and visible.shape == (0,)


def test_bad_camera_file_raises_input_error_with_file_line_key_rule(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("model: hyperbolic\nimage: {width: 640, height: 480}\n"
                   "pinhole: {fx: 400, fy: 400, cx: 319.5, cy: 239.5}\n"
                   "mirror: {a: 0.028, b: 0.023, rim_radius: 0.030, colour: red}\n")
    with pytest.raises(omnisim.InputError) as e:
        omnisim.Camera.load(str(bad))
    assert e.value.file == str(bad)
    assert e.value.line == 4
    assert e.value.key == "mirror.colour"
    assert "unknown" in e.value.rule
    assert isinstance(e.value, ValueError)
    assert str(e.value).startswith(f"{bad}:4: mirror.colour: ")

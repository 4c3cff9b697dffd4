# omnisim.Renderer: numpy arrays over the GL readback, the same pixels as `omnisim render`.
import cv2
import numpy as np
import pytest

import omnisim
from conftest import ROOT

SCENE = ROOT / "scenes" / "msl_stuttgart.yaml"


@pytest.fixture(scope="module")
def scene():
    return omnisim.Scene.load(str(SCENE))


def test_render_shapes_dtypes_and_no_copy(scene):
    r = omnisim.Renderer(scene)
    cam = scene.cameras[0]
    out = r.render(cam, time=0.5, ids=True, depth=True)
    model = scene.camera(cam)
    h, w = model.height, model.width
    assert out["image"].shape == (h, w, 3) and out["image"].dtype == np.uint8
    assert out["ids"].shape == (h, w) and out["ids"].dtype == np.uint16
    assert out["depth"].shape == (h, w) and out["depth"].dtype == np.float32
    for a in out.values():
        assert not a.flags.owndata and a.base is not None  # a view on the renderer's cv::Mat
        assert a.flags.c_contiguous
    assert out["ids"].max() > 0 and (out["depth"] > 0).any()
    # The same time gives the same noise and the same bytes, the first frame included (it once
    # lacked the surface variation: RenderSensor.TheFirstFrameIsRenderedAsEveryLaterOne), with
    # or without ids and depth.
    second = r.render(cam, time=0.5, ids=True, depth=True)
    assert (second["image"] == out["image"]).all()
    only = r.render(cam, time=0.5)
    assert set(only) == {"image"}
    assert (only["image"] == second["image"]).all()
    assert (r.render(0, time=0.5)["image"] == second["image"]).all()
    assert (second["ids"] == out["ids"]).all()


def test_render_matches_the_command_line_to_the_bit(scene, omnisim_cli, tmp_path):
    cam = scene.cameras[0]
    r = omnisim_cli("render", SCENE, "--camera", cam, "--time", "0.25", "--out", tmp_path / "a.png",
                    "--ids", tmp_path / "a_ids.png", "--depth", tmp_path / "a.tiff")
    assert r.returncode == 0, r.stderr
    out = omnisim.render(scene, cam, 0.25, ids=True, depth=True)
    assert (cv2.imread(str(tmp_path / "a.png"), cv2.IMREAD_UNCHANGED) == out["image"]).all()
    assert (cv2.imread(str(tmp_path / "a_ids.png"), cv2.IMREAD_UNCHANGED) == out["ids"]).all()
    depth = cv2.imread(str(tmp_path / "a.tiff"), cv2.IMREAD_UNCHANGED)
    assert depth.dtype == np.float32 and np.array_equal(depth, out["depth"], equal_nan=True)


def test_render_errors(scene):
    r = omnisim.Renderer(scene)
    with pytest.raises(KeyError, match="no camera 'nope'"):
        r.render("nope")
    with pytest.raises(IndexError):
        r.render(99)
    with pytest.raises(ValueError, match="time"):
        r.render(0, time=-1.0)
    with pytest.raises(ValueError, match="supersampling"):
        omnisim.Renderer(scene, supersampling=9)
    with pytest.raises(omnisim.InputError):
        omnisim.Scene.load(str(ROOT / "scenes" / "no_such_scene.yaml"))

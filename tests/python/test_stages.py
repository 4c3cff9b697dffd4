# Python stages in the closed loop: the same run as the C++ stages, to the byte; failures.
import pytest

import omnisim
from conftest import DATA


def test_python_stages_reproduce_the_cpp_stages(omnisim_cli, tmp_path):
    cpp = omnisim_cli("run", DATA / "odometry_cpp.yaml", "--out", tmp_path / "cpp", "--no-progress")
    assert cpp.returncode == 0, cpp.stderr
    py = omnisim_cli("run", DATA / "odometry_python.yaml", "--out", tmp_path / "py", "--no-progress")
    assert py.returncode == 0, py.stderr
    expected = (tmp_path / "cpp" / "metrics.json").read_bytes()
    assert (tmp_path / "py" / "metrics.json").read_bytes() == expected
    for f in ["truth.csv", "estimates.csv"]:
        assert (tmp_path / "py" / f).read_bytes() == (tmp_path / "cpp" / f).read_bytes()
    # The same through the package, in this interpreter.
    result = omnisim.Scenario.load(str(DATA / "odometry_python.yaml")).run()
    assert result.metrics_json().encode() == expected
    assert result.frames_rendered == 8


def test_a_stage_gets_the_frame_and_no_truth():
    import stages_for_tests  # on sys.path once a scenario beside it named it
    sim = omnisim.Scenario.load(str(DATA / "odometry_python.yaml"))
    seen = []
    while sim.step(50):
        for f in sim.frames:
            frame = f.frame
            assert frame.image.shape == (480, 640, 3) and frame.image.dtype.str == "|u1"
            assert not frame.image.flags.writeable
            assert frame.model.model == "hyperbolic" and frame.robot_T_sensor.shape == (4, 4)
            seen.append(frame.index)
    assert seen == list(range(8))
    public = {n for n in dir(omnisim.CameraFrame) if not n.startswith("_")}
    assert public == {"stamp", "index", "camera", "model", "robot_T_sensor", "image"}
    public = {n for n in dir(omnisim.OdometryReading) if not n.startswith("_")}
    assert public == {"stamp", "command_robot", "wheel_twist_robot", "wheel_angles", "odom_T_robot"}
    assert stages_for_tests.NoopPerception  # imported from the scenario's folder


def test_an_exception_ends_the_run_with_exit_4_and_no_output(omnisim_cli, tmp_path):
    out = tmp_path / "out"
    r = omnisim_cli("run", DATA / "stage_raises.yaml", "--out", out, "--no-progress")
    assert r.returncode == 4
    assert "robot r1: perception python stages_for_tests.RaisesAtFrame raised at t = 0.4 s " \
           "(camera omni, frame 2)" in r.stderr
    assert "Traceback (most recent call last)" in r.stderr
    assert "return 1 / 0" in r.stderr and "ZeroDivisionError: division by zero" in r.stderr
    assert not out.exists()
    assert list(tmp_path.iterdir()) == []


def test_an_exception_raises_stage_error_from_python(tmp_path):
    with pytest.raises(omnisim.StageError, match=r"raised at t = 0\.4 s \(camera omni, frame 2\)"):
        omnisim.Scenario.load(str(DATA / "stage_raises.yaml")).run(out=str(tmp_path / "out"))
    assert list(tmp_path.iterdir()) == []
    sim = omnisim.Scenario.load(str(DATA / "stage_raises.yaml"))
    with pytest.raises(omnisim.StageError, match="ZeroDivisionError"):
        while sim.step(100):
            pass
    assert sim.time == pytest.approx(0.4)  # the step of frame 2
    with pytest.raises(ValueError, match="finished"):
        sim.step()


def test_bad_stage_names_fail_at_load_with_the_key(tmp_path):
    text = (DATA / "odometry_python.yaml").read_text()
    cases = [
        (text.replace("module: stages_for_tests, class: NoopPerception", "module: no_such_module, class: X"),
         "module", "cannot import 'no_such_module'"),
        (text.replace("class: NoopPerception", "class: Nope"), "class", "has no class 'Nope'"),
        (text.replace("class: NoopPerception", "class: NoProcess"), "class", "has no method process()"),
        (text.replace("class: NoopPerception", "class: NoopPerception, colour: red"), "colour", "unknown key"),
    ]
    for i, (bad, key, rule) in enumerate(cases):
        path = DATA / f"_bad_{i}.yaml"
        path.write_text(bad)
        try:
            with pytest.raises(omnisim.InputError) as e:
                omnisim.Scenario.load(str(path))
        finally:
            path.unlink()
        assert e.value.key.endswith(key), e.value
        assert rule in e.value.rule
        assert e.value.line == 16


def test_stage_metrics_reach_metrics_json():
    text = (DATA / "odometry_python.yaml").read_text().replace(
        "class: NoopPerception", "class: CountingPerception, params: {label: counted}")
    sim = omnisim.Scenario.from_dict(__import__("yaml").safe_load(text), file=str(DATA / "x.yaml"))
    assert sim.run().metrics["counted.frames"] == 8.0


def test_a_module_that_does_not_import_is_exit_2_before_anything_runs(omnisim_cli, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text((DATA / "odometry_python.yaml").read_text().replace(
        "module: stages_for_tests, class: NoopPerception", "module: no_such_module, class: X"))
    r = omnisim_cli("run", bad, "--out", tmp_path / "out", "--no-progress")
    assert r.returncode == 2
    assert f"{bad}:16: robots[0].perception.module: cannot import 'no_such_module': " \
           "ModuleNotFoundError: No module named 'no_such_module'" in r.stderr
    assert not (tmp_path / "out").exists()

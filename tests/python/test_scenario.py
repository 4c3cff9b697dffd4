# omnisim.Scenario: the same run through `omnisim run` and through Python, to the byte; stepping.
import json

import numpy as np
import pytest

import omnisim
from conftest import DATA, ROOT


def cli_metrics(omnisim_cli, scenario, out):
    r = omnisim_cli("run", scenario, "--out", out, "--no-progress")
    assert r.returncode == 0, r.stderr
    return (out / "metrics.json").read_bytes()


def wall_clock_free(metrics_json):
    """metrics.json without its wall-clock lines: the timing.* group and the stages' own *_ms
    timings (tests/runner/determinism_test.cpp leaves them aside too)."""
    return [line for line in metrics_json.splitlines()
            if '"timing.' not in line and '_ms.' not in line]


def test_run_matches_the_command_line_byte_for_byte(omnisim_cli, tmp_path):
    # Rendered frames, the built-in stages, no wall-clock metrics: metrics.json whole.
    scenario = DATA / "odometry_cpp.yaml"
    expected = cli_metrics(omnisim_cli, scenario, tmp_path / "cli")
    result = omnisim.Scenario.load(str(scenario)).run(out=str(tmp_path / "py"))
    assert (tmp_path / "py" / "metrics.json").read_bytes() == expected
    assert result.metrics_json().encode() == expected
    assert result.frames_rendered == 8
    for f in ["truth.csv", "estimates.csv", "scored.csv"]:
        assert (tmp_path / "py" / f).read_bytes() == (tmp_path / "cli" / f).read_bytes()
    assert json.loads(expected)["metrics"]["localization.position_error_m.max"] > 0


def test_a_shipped_scenario_matches_the_command_line(omnisim_cli, tmp_path):
    # scenarios/gamallo_domus_path.yaml for 3 s: rendered IR fisheye frames, Gamallo et al.'s
    # lights, search and filter, the waypoint controller.
    r = omnisim_cli("run", "gamallo_domus_path", "--duration", "3", "--out", tmp_path / "cli", "--no-progress")
    assert r.returncode in (0, 1), r.stderr  # 1: the full run's expect: thresholds, in 3 s
    result = omnisim.Scenario.load("gamallo_domus_path", duration=3).run(out=str(tmp_path / "py"))
    for f in ["truth.csv", "estimates.csv", "scored.csv"]:
        assert (tmp_path / "py" / f).read_bytes() == (tmp_path / "cli" / f).read_bytes()
    cli = (tmp_path / "cli" / "metrics.json").read_text()
    assert wall_clock_free(result.metrics_json()) == wall_clock_free(cli)
    assert result.metrics["gamallo.mcl.count"] == 3
    assert len(wall_clock_free(cli)) > 40


def test_stepped_run_gives_the_same_metrics(omnisim_cli, tmp_path):
    scenario = DATA / "odometry_cpp.yaml"
    expected = cli_metrics(omnisim_cli, scenario, tmp_path / "cli")
    sim = omnisim.Scenario.load(str(scenario))
    assert sim.name == "odometry_loop" and sim.robots == ["r1"]
    frames, times, xs = [], [], []
    while sim.step(10):
        times.append(sim.time)
        xs.append(sim.truth["r1"][0])
        frames += [(f.robot, f.frame.camera, f.frame.stamp, f.frame.image.shape) for f in sim.frames]
        assert "r1" in sim.truth
    assert times[0] == pytest.approx(0.01) and times[-1] == pytest.approx(1.5)
    assert len(frames) == 8 and frames[2] == ("r1", "omni", 0.4, (480, 640, 3))
    assert xs[-1] > xs[0] + 0.5  # it drives
    rows = sim.estimates
    assert rows.shape[1] == 7 and rows.dtype == np.float64 and len(rows) > 0
    assert sim.truth_rows.shape[1] == 8
    result = sim.finish()
    assert result.metrics_json().encode() == expected
    result.write(str(tmp_path / "py"))
    assert (tmp_path / "py" / "metrics.json").read_bytes() == expected
    with pytest.raises(ValueError, match="finished"):
        sim.step()


def test_from_dict_runs_the_same_scenario_as_its_file(tmp_path):
    path = ROOT / "scenarios" / "waypoint_odometry.yaml"
    import yaml
    d = yaml.safe_load(path.read_text())
    d["metrics"] = ["localization", "control", "odometry"]
    d["duration"] = 3
    a = omnisim.Scenario.from_dict(d, file=str(path)).run()
    b = omnisim.Scenario.load(str(path), duration=3).run()
    ma, mb = a.metrics, b.metrics
    assert {k: v for k, v in mb.items() if not k.startswith("timing.")} == ma
    assert a.truth.shape == b.truth.shape and (a.truth == b.truth).all()


def test_scenario_errors_name_file_line_key_rule(tmp_path):
    import yaml
    d = yaml.safe_load((ROOT / "scenarios" / "waypoint_odometry.yaml").read_text())
    d["wheels"] = 3
    with pytest.raises(omnisim.InputError) as e:
        omnisim.Scenario.from_dict(d)
    assert e.value.key == "wheels" and "unknown key" in e.value.rule and e.value.file == "<dict>"
    assert e.value.line > 1
    with pytest.raises(omnisim.InputError, match="no such scenario"):
        omnisim.Scenario.load("no_such_scenario_name")
    bad = tmp_path / "bad.yaml"
    text = (DATA / "odometry_cpp.yaml").read_text()
    bad.write_text(text.replace("duration: 1.5", "duration: -1"))
    with pytest.raises(omnisim.InputError) as e:
        omnisim.Scenario.load(str(bad))
    line = text.splitlines().index("duration: 1.5") + 1
    assert e.value.file == str(bad) and e.value.key == "duration" and e.value.line == line


def test_scored_errors_as_they_happen_are_what_the_metrics_aggregate():
    # Gamallo's path: the three methods' estimates are scored at their images' stamps.
    sim = omnisim.Scenario.load("gamallo_domus_path")
    counts = []
    while sim.step(200):
        scored = sim.scored
        counts.append(sum(len(rows) for rows in scored.values()))
    assert counts[0] < counts[-1]  # they arrive during the run
    assert all(a <= b for a, b in zip(counts, counts[1:]))
    scored = sim.scored
    result = sim.finish()
    for name in ("gamallo.paper", "gamallo.global", "gamallo.mcl"):
        rows = scored[name]
        assert rows.shape[1] == 3 and rows.dtype == np.float64 and len(rows) > 10
        assert np.all(np.diff(rows[:, 0]) >= 0)
        assert rows[:, 1].mean() == pytest.approx(result.metrics[name + ".position_error_m.mean"], abs=1e-9)
        assert rows[:, 1].max() == pytest.approx(result.metrics[name + ".position_error_m.max"], abs=1e-9)

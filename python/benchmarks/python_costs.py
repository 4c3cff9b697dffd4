"""What Python costs on top of C++ (docs/benchmarks.md, "Python"):

  render   a 640 x 480 hyperbolic frame (scenes/msl_8robots.yaml, camera omni_cyan_4) through
           omnisim.Renderer.render: the wall time of the Python call against the renderer's own
           C++ wall time of the same Render() (RenderTimings::total), frame by frame;
  stage    a no-op Python perception against perception `none`: the runner's
           timing.perception_ms.mean (wall time of Perception::Process per frame, in C++) over
           the same 10 s, 30 frames a second.

  PYTHONPATH=build/python /usr/bin/python3 python/benchmarks/python_costs.py [--frames N]
"""
import argparse
import pathlib
import statistics
import time

import omnisim

ROOT = pathlib.Path(__file__).resolve().parents[2]


class NoopPerception:
    """Finds nothing, touches nothing: what the call itself costs."""

    def __init__(self, context, params):
        pass

    def process(self, frame):
        return None


def bench_render(frames):
    scene = omnisim.Scene.load(str(ROOT / "scenes" / "msl_8robots.yaml"))
    r = omnisim.Renderer(scene)
    camera = "omni_cyan_4"
    for i in range(5):  # the first frames warm the GL up
        r.render(camera, time=i * 0.01)
    python_ms, cpp_ms = [], []
    for i in range(frames):
        t0 = time.perf_counter()
        out = r.render(camera, time=(i + 5) * 0.01)
        python_ms.append(1000.0 * (time.perf_counter() - t0))
        cpp_ms.append(r.last_render_ms)
        assert out["image"].shape == (480, 640, 3)
    print(f"render: {frames} frames 640x480 hyperbolic ({r.gl_renderer})")
    for name, f in [("mean", statistics.fmean), ("median", statistics.median)]:
        p, c = f(python_ms), f(cpp_ms)
        print(f"  {name:6s}  C++ Render() {c:8.3f} ms   Python render() {p:8.3f} ms   "
              f"+{p - c:.3f} ms ({100.0 * (p - c) / c:+.2f} %)")


def scenario(perception):
    return {
        "name": "python_stage_cost", "world": "robocup_msl_2004", "duration": 10, "seed": 1,
        "metrics": ["timing"],
        "robots": [{
            "name": "r1", "team": "cyan", "start": {"position": [-2.5, -1.0], "yaw_deg": 0},
            "cameras": [{"name": "omni", "file": "cameras/default_hyperbolic.yaml",
                         "pose": {"position": [0, 0, 0.80]}, "rate_hz": 30}],
            "perception": perception,
            "localization": {"type": "odometry"},
            "controller": {"type": "scripted", "commands": [{"t": 0, "vx": 0.5}]}}]}


def bench_stage():
    here = str(pathlib.Path(__file__).resolve())
    rows = []
    for label, perception in [("none (C++)", {"type": "none"}),
                              ("python no-op", {"type": "python", "module": "python_costs",
                                                "class": "NoopPerception"})]:
        m = omnisim.Scenario.from_dict(scenario(perception), file=here).run().metrics
        rows.append((label, m["timing.perception_ms.mean"], m["run.frames_rendered"]))
    print("stage: timing.perception_ms.mean over the same run (10 s, 30 Hz)")
    for label, ms, frames in rows:
        print(f"  {label:14s} {ms * 1000.0:8.2f} us per frame ({frames:.0f} frames)")
    print(f"  the Python stage adds {(rows[1][1] - rows[0][1]) * 1000.0:.2f} us per frame")


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--frames", type=int, default=300)
    args = parser.parse_args()
    bench_render(args.frames)
    bench_stage()

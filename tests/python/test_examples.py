# The two example stages of examples/python in closed loop, from their scenario files (shortened).
import omnisim
from conftest import ROOT

EXAMPLES = ROOT / "examples" / "python"


def test_hough_ball_finder_on_the_stuttgart_omni_camera():
    m = omnisim.Scenario.load(str(EXAMPLES / "ball_finder.yaml"), duration=3).run().metrics
    # 3 placements, 10 frames each, the first 2 after each placement not scored (settle_s).
    assert m["ball_finder.ball.frames_found"] == 30
    assert m["ball_finder.ball.count"] >= 22
    assert m["ball_finder.ball.position_error_m.mean"] < 0.05
    assert m["ball_finder.ball.position_error_m.max"] < 0.15


def test_particle_filter_on_sun2004_landmarks():
    m = omnisim.Scenario.load(str(EXAMPLES / "particle_filter.yaml"), duration=6).run().metrics
    assert m["pf.updates"] == m["sun2004.vision.frames"] - 1 == 89  # every frame but the last
    assert m["pf.pose.position_error_m.mean"] < 0.15
    assert m["pf.pose.heading_error_deg.mean"] < 4.0
    # What the filter adds: the robot drives on it, and ends nearer than dead reckoning would.
    assert m["localization.position_error_m.final"] < 0.5 * m["odometry.position_error_m.final"]

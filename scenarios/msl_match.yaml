# Issue 18: a whole RoboCup MSL match, 5 against 5. Every robot carries the default hyperbolic
# omni camera (cameras/default_hyperbolic.yaml, 640 x 480) at 30 Hz, rendered at the default
# quality: 300 omni frames per simulated second, each given to the robot's perception (the ball
# found in the omni image, RFC Stuttgart's detector and tracker: perception stuttgart_ball,
# localization stuttgart on odometry, its omni-only method). The players are a scripted game
# (controller msl_player: a keeper, two defenders, a midfielder and an attacker a side) on their
# own estimates, and each robot's automatic kicker (`kicker:`) fires when the ball lies at it.
# Cyan kicks off (magenta's players `kickoff: wait` outside the centre circle while the ball is
# on the spot). A goal puts the ball back on the centre spot a second later, and so does a ball over a touch or goal line (`match:`).
#
#   omnisim run msl_match --out out/msl_match
#
# The run's real-time factor is timing.realtime_factor; docs/benchmarks.md, "The match".
name: msl_match
description: "MSL match: 5 against 5, every robot's hyperbolic omni camera rendered at 30 Hz"
world: robocup_msl_2004
duration: 20
seed: 1
metrics: [ball, timing]
match: {restart_s: 1.0, restart_at: [0, 0], field: [12, 8]}

# Each robot's kit is written out in full (the loader refuses YAML anchors and aliases).
robots:
  - {name: cyan_1, team: cyan, start: {position: [-5.6, 0.0], yaw_deg: 0}, height: 0.60, mast_height: 0.70,
     mirror_radius: 0.03, mirror_height: 0.018,
     cameras: [{name: omni, file: cameras/default_hyperbolic.yaml, pose: {position: [0, 0, 0.7082]}, rate_hz: 30}],
     perception: {type: stuttgart_ball, colours: colours/stuttgart.yaml, front: none},
     localization: {type: stuttgart, front: none, use: omni},
     controller: {type: msl_player, role: keeper, defends: goal_blue, attacks: goal_yellow, home: [-5.6, 0]},
     kicker: {speed: 7}}
  - {name: cyan_2, team: cyan, start: {position: [-3.5, 1.5], yaw_deg: 0}, height: 0.60, mast_height: 0.70,
     mirror_radius: 0.03, mirror_height: 0.018,
     cameras: [{name: omni, file: cameras/default_hyperbolic.yaml, pose: {position: [0, 0, 0.7082]}, rate_hz: 30}],
     perception: {type: stuttgart_ball, colours: colours/stuttgart.yaml, front: none},
     localization: {type: stuttgart, front: none, use: omni},
     controller: {type: msl_player, role: defender, defends: goal_blue, attacks: goal_yellow, home: [-3.5, 1.5]},
     kicker: {speed: 7}}
  - {name: cyan_3, team: cyan, start: {position: [-3.5, -1.5], yaw_deg: 0}, height: 0.60, mast_height: 0.70,
     mirror_radius: 0.03, mirror_height: 0.018,
     cameras: [{name: omni, file: cameras/default_hyperbolic.yaml, pose: {position: [0, 0, 0.7082]}, rate_hz: 30}],
     perception: {type: stuttgart_ball, colours: colours/stuttgart.yaml, front: none},
     localization: {type: stuttgart, front: none, use: omni},
     controller: {type: msl_player, role: defender, defends: goal_blue, attacks: goal_yellow, home: [-3.5, -1.5]},
     kicker: {speed: 7}}
  - {name: cyan_4, team: cyan, start: {position: [-1.2, 1.0], yaw_deg: 0}, height: 0.60, mast_height: 0.70,
     mirror_radius: 0.03, mirror_height: 0.018,
     cameras: [{name: omni, file: cameras/default_hyperbolic.yaml, pose: {position: [0, 0, 0.7082]}, rate_hz: 30}],
     perception: {type: stuttgart_ball, colours: colours/stuttgart.yaml, front: none},
     localization: {type: stuttgart, front: none, use: omni},
     controller: {type: msl_player, role: attacker, defends: goal_blue, attacks: goal_yellow, home: [-1.2, 1.0]},
     kicker: {speed: 7}}
  - {name: cyan_5, team: cyan, start: {position: [-1.2, -1.0], yaw_deg: 0}, height: 0.60, mast_height: 0.70,
     mirror_radius: 0.03, mirror_height: 0.018,
     cameras: [{name: omni, file: cameras/default_hyperbolic.yaml, pose: {position: [0, 0, 0.7082]}, rate_hz: 30}],
     perception: {type: stuttgart_ball, colours: colours/stuttgart.yaml, front: none},
     localization: {type: stuttgart, front: none, use: omni},
     controller: {type: msl_player, role: defender, defends: goal_blue, attacks: goal_yellow, home: [-1.5, -1.5], follow: 0.6},
     kicker: {speed: 7}}
  - {name: magenta_1, team: magenta, start: {position: [5.6, 0.0], yaw_deg: 180}, height: 0.60, mast_height: 0.70,
     mirror_radius: 0.03, mirror_height: 0.018,
     cameras: [{name: omni, file: cameras/default_hyperbolic.yaml, pose: {position: [0, 0, 0.7082]}, rate_hz: 30}],
     perception: {type: stuttgart_ball, colours: colours/stuttgart.yaml, front: none},
     localization: {type: stuttgart, front: none, use: omni},
     controller: {type: msl_player, role: keeper, defends: goal_yellow, attacks: goal_blue, home: [5.6, 0],
                  kickoff: wait},
     kicker: {speed: 7}}
  - {name: magenta_2, team: magenta, start: {position: [3.5, -1.5], yaw_deg: 180}, height: 0.60, mast_height: 0.70,
     mirror_radius: 0.03, mirror_height: 0.018,
     cameras: [{name: omni, file: cameras/default_hyperbolic.yaml, pose: {position: [0, 0, 0.7082]}, rate_hz: 30}],
     perception: {type: stuttgart_ball, colours: colours/stuttgart.yaml, front: none},
     localization: {type: stuttgart, front: none, use: omni},
     controller: {type: msl_player, role: defender, defends: goal_yellow, attacks: goal_blue, home: [3.5, -1.5],
                  kickoff: wait},
     kicker: {speed: 7}}
  - {name: magenta_3, team: magenta, start: {position: [3.5, 1.5], yaw_deg: 180}, height: 0.60, mast_height: 0.70,
     mirror_radius: 0.03, mirror_height: 0.018,
     cameras: [{name: omni, file: cameras/default_hyperbolic.yaml, pose: {position: [0, 0, 0.7082]}, rate_hz: 30}],
     perception: {type: stuttgart_ball, colours: colours/stuttgart.yaml, front: none},
     localization: {type: stuttgart, front: none, use: omni},
     controller: {type: msl_player, role: defender, defends: goal_yellow, attacks: goal_blue, home: [3.5, 1.5],
                  kickoff: wait},
     kicker: {speed: 7}}
  - {name: magenta_4, team: magenta, start: {position: [1.2, -1.0], yaw_deg: 180}, height: 0.60, mast_height: 0.70,
     mirror_radius: 0.03, mirror_height: 0.018,
     cameras: [{name: omni, file: cameras/default_hyperbolic.yaml, pose: {position: [0, 0, 0.7082]}, rate_hz: 30}],
     perception: {type: stuttgart_ball, colours: colours/stuttgart.yaml, front: none},
     localization: {type: stuttgart, front: none, use: omni},
     controller: {type: msl_player, role: attacker, defends: goal_yellow, attacks: goal_blue, home: [1.2, -1.0],
                  kickoff: wait},
     kicker: {speed: 7}}
  - {name: magenta_5, team: magenta, start: {position: [1.2, 1.0], yaw_deg: 180}, height: 0.60, mast_height: 0.70,
     mirror_radius: 0.03, mirror_height: 0.018,
     cameras: [{name: omni, file: cameras/default_hyperbolic.yaml, pose: {position: [0, 0, 0.7082]}, rate_hz: 30}],
     perception: {type: stuttgart_ball, colours: colours/stuttgart.yaml, front: none},
     localization: {type: stuttgart, front: none, use: omni},
     controller: {type: msl_player, role: defender, defends: goal_yellow, attacks: goal_blue, home: [1.5, 1.5], follow: 0.6,
                  kickoff: wait},
     kicker: {speed: 7}}

ball:
  position: [0.0, 0.0]

# The scripted game must be played: the attackers find the ball and shoot (seed 1: 6 kicks).
expect:
  match.kicks: {min: 2}

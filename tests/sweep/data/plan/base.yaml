# The base scenario of SweepCli.ThePlanIsTheSameBytesAsBeforeItsWorldWasLoadedOnce: two worlds
# (an axis), props added to each job's copy of its world, a camera file the sweep changes.
name: plan_golden
world: robocup_msl_2004
duration: 1
seed: 1
robots:
  - name: r1
    team: cyan
    start: {position: [-2.5, -1.0], yaw_deg: 0}
    cameras:
      - {name: omni, file: omni.yaml, pose: {position: [0, 0, 0.80]}, rate_hz: 10}
    localization: {type: odometry}
    controller: {type: waypoint, speed: 1.0, waypoints: [{position: [-1.5, -1.0]}]}
props:
  - cylinder: {name: stand, position: [0, 2, 0.3], radius: 0.05, height: 0.6, colour: grey}
metrics: [localization, control]

# Sun, Cao and Hong (2004), Fig. 5: Jiaolong turns once on the spot at (-1.5, 0.5), both goals
# in view, the ball 1 m away. Scored: the heading (and position) of every frame-by-frame
# estimate over the full turn, the case shares, and the ball; the perception reports the area
# ratio K of the goals and the ball in the panorama and in the original circular image, whose
# spread over the turn shows K's invariance in the panorama (docs/results/sun2004.md).
name: sun2004_rotate
description: "Sun 2004 Fig. 5: one full turn on the spot, both goals visible"
world: robocup_msl_2004
duration: 12.5
seed: 1
metrics: [localization, timing]

robots:
  - name: jiaolong
    team: cyan
    height: 0.45
    mast_height: 0.60
    mirror_radius: 0.06
    mirror_height: 0.025
    start: {position: [-1.5, 0.5], yaw_deg: 0}
    cameras:
      - {name: omni, file: cameras/sun2004_conical.yaml, pose: {position: [0, 0, 0.60]},
         rate_hz: 15, sensor: {noise_sigma: 2.5, blur_sigma: 0.5}}
    perception: {type: sun2004, colours: colours/sun2004_conical.yaml, compare_original: true}
    localization: {type: sun2004, use: frame}
    processing_time: 0.05
    # 30 degrees per second for 12 s: one turn.
    controller: {type: scripted, commands: [{t: 0, omega_deg: 30}, {t: 12}]}

ball: {position: [-0.5, 0.5]}

# Every frame, for `omnisim sun2004-view` (K over the turn).
frames: {every: 1}

expect:
  sun2004.case_share.I: {min: 1.0}
  sun2004.case_I.position_error_m.mean: {max: 0.10}
  sun2004.case_I.heading_error_deg.mean: {max: 1.0}
  # K's invariance in the panorama (Fig. 5), and its dependence on the heading in the original.
  sun2004.k.panorama.goal_yellow.cv: {max: 0.05}
  sun2004.k.panorama.goal_blue.cv: {max: 0.05}
  sun2004.k.original.goal_yellow.cv: {min: 0.10}
  sun2004.k.original.goal_blue.cv: {min: 0.10}

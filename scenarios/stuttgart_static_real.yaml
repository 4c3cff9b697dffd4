# RFC Stuttgart (seed 001), the static-ball test of Tables I and II under the paper's
# conditions (issue 14): stuttgart_static's 14 positions, with the physical cameras differing
# from the calibration the software has. Every value was chosen, its source beside it, before
# this scenario was first run; docs/results/stuttgart.md ("Under the paper's conditions") puts
# its tables beside the paper's, and scenarios/sweeps/stuttgart_real_sensitivity.yaml
# switches each effect off alone.
#
# The paper (Sec. III.B, IV): both cameras "have been calibrated independently before the
# localization tests"; it names two decalibrations, "small decalibrations concerning the
# midpoint of" the omni image and "a decalibration of the heading" (the pan) of the
# perspective camera, but gives no sizes. The sizes are therefore chosen, the same for every
# seed paper's hand-built rig of its time (vstereo_grid_real has the same):
#   the image centre   1 px per axis per camera: chosen, a calibrated camera's residual
#   the focal length   1 % per camera: chosen
#   the mount          each camera 2 mm (x, y, z) and 0.5 degrees (roll, pitch, yaw, the pan
#                      included) off its nominal pose: chosen, a mount aligned by hand
#   the omni mirror    tilted 0.5 degrees (x, y) and moved 0.5 mm (x, y, z) against its lens:
#                      chosen, a mirror fitted to its lens by hand (added with the misaligned
#                      mirror of 2026-12-24, before the first run that had it)
#   the ground truth   the ball's place "measured manually" (Sec. IV, Table II's caption):
#                      `reference: {ball_sigma_m: 0.01}`, 1 cm per axis, one reading per
#                      placement: chosen, a tape from the robot's centre (inside its body) to
#                      a ball's centre (not marked on it), read to about a centimetre; added
#                      after the first runs of this profile (2026-12-24, fourth session),
#                      chosen before any run that had it
# Not modelled (docs/results/stuttgart.md says what each would add): the front lens's own
# distortion.
#
#   omnisim run stuttgart_static_real --out out/stuttgart_static_real
#   /usr/bin/python3 scripts/stuttgart_figures.py tables out/stuttgart_static_real
name: stuttgart_static_real
description: "RFC Stuttgart: Tables I and II under the paper's conditions (calibration and mount errors of both cameras, the omni mirror misaligned)"
world: robocup_msl_2004
duration: 14
seed: 1
metrics: [ball, timing]
# The paper's manual measurement of where the ball lay (above): the scored errors are against it.
reference: {ball_sigma_m: 0.01}

robots:
  - name: rfc_1
    team: magenta
    start: {position: [-3.0, 0.0], yaw_deg: 0}
    height: 0.60
    mast_height: 0.785
    mirror_radius: 0.037
    mirror_height: 0.0165
    cameras:
      - {name: omni, file: cameras/stuttgart_omni.yaml, pose: {position: [0, 0, 0.80]},
         rate_hz: 30, sensor: {noise_sigma: 2.5, blur_sigma: 0.5},
         truth: {centre_px: {sigma: [1.0, 1.0]}, focal_scale: {sigma: 0.01},
                 mount: {position_m: {sigma: [0.002, 0.002, 0.002]}, rotate_deg: {sigma: [0.5, 0.5, 0.5]}},
                 mirror_tilt_deg: {sigma: [0.5, 0.5]}, mirror_offset_m: {sigma: [0.0005, 0.0005, 0.0005]}}}
      # OpenCV frame (x right, y down, z forward): looking along the robot's +x, 0.50 m up;
      # half a frame after the omni camera.
      - {name: front, file: cameras/stuttgart_front.yaml,
         pose: {position: [0.25, 0, 0.50], rpy_deg: [-90, 0, -90]}, rate_hz: 30, phase_s: 0.0167,
         sensor: {noise_sigma: 2.5, blur_sigma: 0.5},
         truth: {centre_px: {sigma: [1.0, 1.0]}, focal_scale: {sigma: 0.01},
                 mount: {position_m: {sigma: [0.002, 0.002, 0.002]}, rotate_deg: {sigma: [0.5, 0.5, 0.5]}}}}
    perception: {type: stuttgart_ball, colours: colours/stuttgart.yaml}
    localization: {type: stuttgart}
    controller: {type: scripted, commands: [{t: 0}]}

ball:
  # One position a second, the ball at rest (its centre; [x, y]: on the ground).
  placements:
    every_s: 1.0
    # Estimates of the first 0.2 s after each placement are not scored (the paper measured a
    # ball lying still, not the jump).
    settle_s: 0.2
    positions:
      - [-1.176, -0.797, 0.450]  #  0: 1.99 m at -23.6 deg, on a 0.34 m stand
      - [-1.852, -0.351, 0.550]  #  1: 1.20 m at -17.0 deg, on a 0.44 m stand
      - [-0.107, -0.754]         #  2: 2.99 m at -14.6 deg, on the ground
      - [-1.142, -0.395]         #  3: 1.90 m at -12.0 deg, on the ground
      - [-0.046, -0.521, 0.350]  #  4: 3.00 m at -10.0 deg, on a 0.24 m stand
      - [-1.411, -0.189]         #  5: 1.60 m at -6.8 deg, on the ground
      - [-0.604, -0.142, 0.650]  #  6: 2.40 m at -3.4 deg, on a 0.54 m stand
      - [-1.002, 0.091]         #  7: 2.00 m at +2.6 deg, on the ground
      - [-1.610, 0.166, 0.300]  #  8: 1.40 m at +6.8 deg, on a 0.19 m stand
      - [-0.150, 0.482]         #  9: 2.89 m at +9.6 deg, on the ground
      - [-1.344, 0.382, 0.600]  # 10: 1.70 m at +13.0 deg, on a 0.49 m stand
      - [-0.825, 0.749, 0.400]  # 11: 2.30 m at +19.0 deg, on a 0.29 m stand
      - [-0.506, 1.033, 0.500]  # 12: 2.70 m at +22.5 deg, on a 0.39 m stand
      - [-0.304, 1.292]         # 13: 2.99 m at +25.6 deg, on the ground

# The stands: 2 cm thin grey cylinders from the floor to 0.11 m below each raised ball's centre.
props:
  - cylinder: {name: stand_0, position: [-1.176, -0.797, 0.1700], radius: 0.02, height: 0.340, colour: grey}
  - cylinder: {name: stand_1, position: [-1.852, -0.351, 0.2200], radius: 0.02, height: 0.440, colour: grey}
  - cylinder: {name: stand_4, position: [-0.046, -0.521, 0.1200], radius: 0.02, height: 0.240, colour: grey}
  - cylinder: {name: stand_6, position: [-0.604, -0.142, 0.2700], radius: 0.02, height: 0.540, colour: grey}
  - cylinder: {name: stand_8, position: [-1.610, 0.166, 0.0950], radius: 0.02, height: 0.190, colour: grey}
  - cylinder: {name: stand_10, position: [-1.344, 0.382, 0.2450], radius: 0.02, height: 0.490, colour: grey}
  - cylinder: {name: stand_11, position: [-0.825, 0.749, 0.1450], radius: 0.02, height: 0.290, colour: grey}
  - cylinder: {name: stand_12, position: [-0.506, 1.033, 0.1950], radius: 0.02, height: 0.390, colour: grey}

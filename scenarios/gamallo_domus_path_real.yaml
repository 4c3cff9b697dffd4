# Gamallo et al. (seed 003), Sec. V, under the paper's conditions (issue 14): the experiment of
# gamallo_domus_path, with the robot's software given what a real team would have had, not the
# world as rendered. Every value below was chosen, and its source written beside it, before
# this scenario was first run; docs/results/gamallo.md ("Under the paper's conditions") puts
# its prediction beside the paper's 0.53 m / 2.42 m / 3 degrees, and
# scenarios/sweeps/gamallo_real_sensitivity.yaml switches each effect off alone.
#
# What the profile has (the belief is cameras/gamallo_fisheye.yaml and Table I; the truth
# differs from both):
#   the survey of the lights   the map is Table I as printed; the lamps are not (survey:)
#   the lens's calibration     the physical lens differs from the model the software has (truth:)
#   the camera's mount         the camera on its 1.5 m support is not exactly level nor aligned
#                              with the robot's heading (truth.mount)
#   the camera of the time     a long exposure while the robot drives, lamps that saturate
#                              and bloom in the IR-pass image (sensor:)
#   the floor                  the support's swing on the irregular floor, as in the ideal run
#   daylight and glass        the paper names neither windows nor a time of day; it ran among
#                              visitors ("a crowded environment", Sec. VI), so in opening hours,
#                              by day. The window band is our world's (docs/scenes.md): daylight
#                              through it (render.daylight, its value and source in
#                              worlds/museum_domus.yaml: an overcast sky), the lamps mirrored in
#                              its glass (render.reflections: Fresnel, float glass), and the
#                              lens's veiling glare (sensor.glare)
#   the ground truth           "All images were labeled with the corresponding laser position"
#                              (Sec. V), a laser localizer on the grid map of Fig. 10(a):
#                              reference: 5 cm in x and y and 1 degree in heading a reading
#                              (chosen: the paper gives no figure for its laser's error; a few
#                              centimetres and about a degree is what a laser localizer on its
#                              own map gives, and the label is the scan nearest the image in
#                              time). Added 2026-12-24 (fourth session), chosen before any run
#                              that had it
# What it does not have (docs/results/gamallo.md says what each would add): reflections of the
# lamps on the floor (the upward fisheye sees the floor only at its rim); sun patches; a lens
# that is not central.
name: gamallo_domus_path_real
description: Gamallo et al.'s experiment under the paper's conditions (surveyed map, calibration and mount errors, exposure, bloom, daylight, reflections, glare)
world: museum_domus
duration: 60
seed: 1

# The map: Table I. Its coordinates are printed to 0.01 m, but three of its six columns of
# type E and A lamps to 0.1 m only (x = 5.9, 15.8, 21.1), and the E and A rows share those
# columns exactly (E3 and A3 at 5.9, E4 and A4 at 10.56, E5 and A5 at 15.8, E6 and A6 at 21.1):
# the positions of a plan's grid, not of each lamp measured. Rounding to 0.1 m alone is a
# standard deviation of 0.1 / sqrt(12) = 0.029 m; sigma_m 0.05 m: chosen, that rounding plus
# the lamps' own placement against the plan (no source gives a number for it).
# height_sigma_m 0.13 m: the standard deviation of the six type E heights that Table I gives
# (11.24 to 11.60 m), while five of its six type A lamps share one height, 10.50 m, a nominal
# value: the heights the software believes are as far off as the measured ones vary.
survey: {sigma_m: 0.05, height_sigma_m: 0.13}

# The laser's pose each image was labelled with (above): the scored errors are against it.
reference: {position_sigma_m: 0.05, heading_sigma_deg: 1.0}

robots:
  - name: guide
    kind: guide
    start: {position: [-2.0, -6.0], yaw_deg: 0}
    cameras:
      - name: ceiling
        file: cameras/gamallo_fisheye.yaml
        pose: {position: [0, 0, 1.80]}
        rate_hz: 1
        phase_s: 0.5
        # As gamallo_domus_path (its IR filter, noise, blur and vignetting), and:
        # exposure_s 0.04: chosen, one PAL frame (1/25 s): an IR-pass filter leaves the camera
        #   little light, and the paper names no shutter speed; the robot drives at 0.4 m/s and
        #   turns while the shutter is open.
        # bloom 0.3, bloom_sigma_px 6: the lamps saturate in the paper's Fig. 2(b) and 9(a, b)
        #   (white discs with a halo); the strength and size are chosen from those figures'
        #   look, not from a measurement.
        # glare 0.02, glare_sigma_px 120: veiling glare of a few per cent of the light (ISO
        #   9358's veiling glare index of photographic lenses; Talvala et al., SIGGRAPH 2007),
        #   the low end for a fisheye of many elements; the width chosen, a quarter of the
        #   image circle; not measured on the paper's lens.
        sensor: {ir_filter: true, noise_sigma: 2.0, blur_sigma: 0.7, vignetting: 0.15,
                 exposure_s: 0.04, bloom: 0.3, bloom_sigma_px: 6, glare: 0.02, glare_sigma_px: 120}
        truth:
          # The lens's calibration (the paper gives the model, eq. (1), but no procedure and no
          # coefficients): the image centre 1 px off per axis and the focal length 0.5 %:
          # chosen as a calibrated fisheye's residual error (its centre is the least certain
          # of its parameters: Hartley and Kang, MSR-TR-2005-42), not measured on this lens.
          centre_px: {sigma: [1.0, 1.0]}
          focal_scale: {sigma: 0.005}
          # The mount: Sec. VI, "the environment has an irregular floor, it produces swinging
          # in the camera support"; the support is 1.5 m tall (Sec. I). A static error of 0.5
          # degrees in roll, pitch and yaw: chosen, the same size as the swing modelled below
          # (yaw: the camera turned against the robot's heading on its support).
          mount: {rotate_deg: {sigma: [0.5, 0.5, 0.5]}}
    mount_swing: {roll_deg: 0.5, pitch_deg: 0.5, correlation_length: 0.25}
    perception: {type: gamallo_lights}
    localization: {type: gamallo_mcl, seed_detections: 5, refine: true,
                   refine_tilt: true,
                   paper_baseline: true}
    processing_time: 0.05
    controller:
      type: waypoint
      speed: 0.4
      lookahead: 0.5
      final_tolerance: 0.05
      waypoints:
        - {position: [9.0, -6.0]}
        - {position: [13.0, -3.2]}
        - {position: [17.0, -3.2]}
        - {position: [17.0, 0.5]}

# The world's daylight through its window band and the lamps' reflections in its glass
# (docs/scenes.md, "Daylight and reflections"; values and sources in worlds/museum_domus.yaml).
render: {daylight: true, reflections: true}

frames: {every: 10}
# The issue's target for our method under the paper's profile: at least a 3x margin over the
# paper's 0.53 m mean (0.18 m). The paper's own method's figure is a prediction, not a target
# of the exit code: docs/results/gamallo.md puts it beside the published one.
expect:
  gamallo.global.position_error_m.mean: {max: 0.18}

# Gamallo et al., seed 003: the guide robot in the Domus museum with its fisheye camera 1.8 m
# above the floor looking up at the ceiling lights, visitors around it, and a static camera.
# The `ceiling_ir` camera is the same camera with the IR filter of Sec. VI (lights bright,
# everything else dark): a camera option, not another world.
world: museum_domus
description: guide robot under the Domus ceiling lights, plain and IR-filtered fisheye

props:
  # Visitors: a body and a head each.
  - cylinder: {name: person_1, position: [7.0, -4.0, 0.8], radius: 0.22, height: 1.6, colour: [0.20, 0.25, 0.45]}
  - sphere: {name: person_1, position: [7.0, -4.0, 1.72], radius: 0.11, colour: [0.80, 0.62, 0.50]}
  - cylinder: {name: person_2, position: [3.5, -6.5, 0.85], radius: 0.22, height: 1.7, colour: [0.45, 0.15, 0.12]}
  - sphere: {name: person_2, position: [3.5, -6.5, 1.82], radius: 0.11, colour: [0.70, 0.52, 0.40]}

robots:
  - name: guide
    kind: guide
    pose: {position: [5.0, -5.0], yaw_deg: 30}

cameras:
  # Optical axis (sensor z) straight up: no rotation.
  - name: ceiling
    file: cameras/gamallo_fisheye.yaml
    mounted_on: guide
    pose: {position: [0, 0, 1.80], rpy_deg: [0, 0, 0]}
  - name: ceiling_ir
    file: cameras/gamallo_fisheye.yaml
    mounted_on: guide
    pose: {position: [0, 0, 1.80], rpy_deg: [0, 0, 0]}
    sensor: {ir_filter: true}
  # The same with the lamps' bloom and the lens's veiling glare of gamallo_domus_path_real
  # (docs/rendering.md, "bloom" and "glare").
  - name: ceiling_ir_glare
    file: cameras/gamallo_fisheye.yaml
    mounted_on: guide
    pose: {position: [0, 0, 1.80], rpy_deg: [0, 0, 0]}
    sensor: {ir_filter: true, bloom: 0.3, bloom_sigma_px: 6, glare: 0.02, glare_sigma_px: 120}
  # A static camera under the low ceiling (world_T_sensor).
  - name: static_b
    file: cameras/gamallo_fisheye.yaml
    pose: {position: [22.0, 1.5, 1.80], rpy_deg: [0, 0, 0]}

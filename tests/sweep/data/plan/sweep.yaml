scenario: base.yaml
seeds: [3, 4]
axes:
  world: [robocup_msl_2004, vertical_stereo_field]
  robots.r1.cameras.omni.file.mirror.a: [0.0233, 0.025]
  robots.r1.cameras.omni.sensor.noise_sigma: [0, 2]

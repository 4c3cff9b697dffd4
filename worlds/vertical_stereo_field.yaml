# The small soccer field of the omni-directional vertical stereo paper (seed 002, Sec. 3.1,
# Figs. 6-7): four landmark posts a, b, c, d at (+-2.010, +-1.000) m. The paper gives only the
# posts' positions; their size and colours, the carpet and the room are chosen (docs/scenes.md).
#
# World frame: the paper's base frame Sigma_B, origin at the centre of the four posts, x along
# the long side (the drive goes from (-1.5, 0) to (1.5, 0)), z up, metres.
name: vertical_stereo_field
description: four coloured posts at (+-2.010, +-1.000) m on a green carpet (vertical stereo paper)

palette:
  carpet: [0.12, 0.45, 0.14]
  lab_floor: [0.40, 0.38, 0.36]
  lab_wall: [0.75, 0.74, 0.70]

illumination:
  ambient: 0.40
  directional:
    - {direction: [0.2, -0.3, -1.0], intensity: 0.60}

objects:
  # The lab floor (10.4 x 7.4 m) is a frame around the 5 x 3 m carpet, not a slab under it (see
  # robocup_msl_2004.yaml).
  - box: {name: floor, position: [0, 2.6, -0.052], size: [10.4, 2.2, 0.1], colour: lab_floor, variation: 0.05}
  - box: {name: floor, position: [0, -2.6, -0.052], size: [10.4, 2.2, 0.1], colour: lab_floor, variation: 0.05}
  - box: {name: floor, position: [3.85, 0, -0.052], size: [2.7, 3.0, 0.1], colour: lab_floor, variation: 0.05}
  - box: {name: floor, position: [-3.85, 0, -0.052], size: [2.7, 3.0, 0.1], colour: lab_floor, variation: 0.05}
  - box: {name: wall, position: [5.1, 0, 1.25], size: [0.2, 7.4, 2.5], colour: lab_wall}
  - box: {name: wall, position: [-5.1, 0, 1.25], size: [0.2, 7.4, 2.5], colour: lab_wall}
  - box: {name: wall, position: [0, 3.6, 1.25], size: [10.4, 0.2, 2.5], colour: lab_wall}
  - box: {name: wall, position: [0, -3.6, 1.25], size: [10.4, 0.2, 2.5], colour: lab_wall}
  - box: {name: carpet, position: [0, 0, -0.005], size: [5.0, 3.0, 0.01], colour: carpet, variation: 0.12}
  # The posts: cylinders 0.10 m in diameter and 1.0 m high (chosen: thin and tall, "high
  # landmarks" visible over obstacles), one colour each so that each can be told apart.
  # a and b lie on x = -2.010 (the circle of eq. (2) through a and b has its centre at a1 on
  # the x axis), c and d on x = +2.010; counter-clockwise from a = (-2.010, -1.000).
  - cylinder: {name: post_a, position: [-2.010, -1.000, 0.5], radius: 0.05, height: 1.0, colour: red, specular: 0.2}
  - cylinder: {name: post_b, position: [-2.010, 1.000, 0.5], radius: 0.05, height: 1.0, colour: green, specular: 0.2}
  - cylinder: {name: post_c, position: [2.010, 1.000, 0.5], radius: 0.05, height: 1.0, colour: blue, specular: 0.2}
  - cylinder: {name: post_d, position: [2.010, -1.000, 0.5], radius: 0.05, height: 1.0, colour: yellow, specular: 0.2}

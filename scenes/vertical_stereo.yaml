# Omni-directional vertical stereo, seed 002: the robot at the start of the drive (-1.5, 0)
# with its two coaxial omnidirectional cameras 0.30 m apart, the four posts of the field, and
# the 75 mm radius ball on a stand at the obstacle position (0, 0), 0.30 m above the lower
# camera's viewpoint (Table 1's cell L = 1500, Z = 300 lies between its columns 1400 and 1600).
world: vertical_stereo_field
description: vertical stereo robot at (-1.5, 0), ball obstacle on a stand at (0, 0)

props:
  - sphere: {name: obstacle_ball, position: [0, 0, 0.70], radius: 0.075, colour: orange, specular: 0.4}
  - cylinder: {name: obstacle_stand, position: [0, 0, 0.3125], radius: 0.01, height: 0.625, colour: grey}
  - cylinder: {name: obstacle_stand, position: [0, 0, 0.005], radius: 0.12, height: 0.01, colour: grey}

robots:
  # The body and the lower camera unit (its mirror, a = 0.030, c = 0.035: vertex 5 mm below
  # F1, rim 22.6 mm above it). The upper unit is not drawn (cameras/vertical_stereo_*.yaml),
  # the pillar that holds it is.
  - name: stereo_robot
    team: cyan
    pose: {position: [-1.5, 0.0], yaw_deg: 0}
    footprint: [0.40, 0.40]
    height: 0.30
    mast_height: 0.395
    mirror_radius: 0.0295
    mirror_height: 0.028
    # The support pillar that holds the upper unit (Sec. 3, Fig. 5: "Occlusion occurs by the
    # support pillar in the image of lower camera"). chosen: the paper gives no dimensions. A
    # 12 mm radius rod 0.06 m behind the axis (behind: the drive's obstacle ahead stays in
    # view), from the top of the lower mirror (0.423 m, on the lower unit's top plate) to the
    # upper unit's camera board (0.60 m: its pinhole F2 lies 2c = 0.07 m below its viewpoint
    # at 0.70 m, the board camera 3 cm below that). From the lower viewpoint it hides the
    # azimuths within asin(0.012 / 0.06) = 11.5 deg of 180 deg, at elevations from 17.7 to
    # 25.6 deg (its bottom edge) up to the field's upper limit, 37.5 deg
    # (scene::PillarBlockedSector); the upper camera sees its top end near its nadir. Colour:
    # black anodised aluminium, chosen.
    pillar: {offset: [-0.06, 0.0], radius: 0.012, from_z: 0.423, to_z: 0.60, colour: [0.12, 0.12, 0.13]}

cameras:
  - name: lower
    file: cameras/vertical_stereo_lower.yaml
    mounted_on: stereo_robot
    pose: {position: [0, 0, 0.40], rpy_deg: [0, 0, 0]}
  - name: upper
    file: cameras/vertical_stereo_upper.yaml
    mounted_on: stereo_robot
    pose: {position: [0, 0, 0.70], rpy_deg: [0, 0, 0]}

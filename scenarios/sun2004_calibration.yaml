# Sun, Cao and Hong (2004), Sec. 3.1 and Fig. 6: distance calibration as the paper does it, the
# ball at known distances. The ball rests on the centre spot and Jiaolong stands 0.8 to 5 m
# from it (17 placements along -x, facing it, then the same turned by 90 degrees so that the
# ball is seen at another azimuth); every frame is written, and `omnisim sun2004-calibrate`
# reads the ball blob's image radius per frame, fits radius -> distance through the paper's
# Lagrange polynomial, a monotone cubic and the camera-model curve on the nodes, and judges
# them at the other distances:
#
#   omnisim run sun2004_calibration --out out/sun2004_calibration
#   omnisim sun2004-calibrate out/sun2004_calibration/frames --camera cameras/sun2004_conical.yaml \
#       --colours colours/sun2004_conical.yaml \
#       --distances 0.8,0.9,1,1.25,1.5,1.75,2,2.25,2.5,2.75,3,3.25,3.5,3.75,4,4.5,5 \
#       --nodes 0.8,1,1.5,2,2.5,3,3.5,4,5
name: sun2004_calibration
description: "Sun 2004 Fig. 6: the ball at 17 known distances, for the distance calibration"
world: robocup_msl_2004
duration: 6.9
seed: 1
metrics: [timing]

robots:
  - name: jiaolong
    team: cyan
    height: 0.45
    mast_height: 0.60
    mirror_radius: 0.06
    mirror_height: 0.025
    placements:
      every_s: 0.2
      poses:
        - {position: [-0.8, 0]}
        - {position: [-0.9, 0]}
        - {position: [-1.0, 0]}
        - {position: [-1.25, 0]}
        - {position: [-1.5, 0]}
        - {position: [-1.75, 0]}
        - {position: [-2.0, 0]}
        - {position: [-2.25, 0]}
        - {position: [-2.5, 0]}
        - {position: [-2.75, 0]}
        - {position: [-3.0, 0]}
        - {position: [-3.25, 0]}
        - {position: [-3.5, 0]}
        - {position: [-3.75, 0]}
        - {position: [-4.0, 0]}
        - {position: [-4.5, 0]}
        - {position: [-5.0, 0]}
        - {position: [-0.8, 0], yaw_deg: 90}
        - {position: [-0.9, 0], yaw_deg: 90}
        - {position: [-1.0, 0], yaw_deg: 90}
        - {position: [-1.25, 0], yaw_deg: 90}
        - {position: [-1.5, 0], yaw_deg: 90}
        - {position: [-1.75, 0], yaw_deg: 90}
        - {position: [-2.0, 0], yaw_deg: 90}
        - {position: [-2.25, 0], yaw_deg: 90}
        - {position: [-2.5, 0], yaw_deg: 90}
        - {position: [-2.75, 0], yaw_deg: 90}
        - {position: [-3.0, 0], yaw_deg: 90}
        - {position: [-3.25, 0], yaw_deg: 90}
        - {position: [-3.5, 0], yaw_deg: 90}
        - {position: [-3.75, 0], yaw_deg: 90}
        - {position: [-4.0, 0], yaw_deg: 90}
        - {position: [-4.5, 0], yaw_deg: 90}
        - {position: [-5.0, 0], yaw_deg: 90}
    cameras:
      - {name: omni, file: cameras/sun2004_conical.yaml, pose: {position: [0, 0, 0.60]},
         rate_hz: 5, phase_s: 0.1, sensor: {noise_sigma: 2.5, blur_sigma: 0.5}}
    perception: {type: none}
    localization: {type: odometry}
    controller: {type: scripted, commands: [{t: 0}]}

frames: {every: 1}

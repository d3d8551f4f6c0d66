%YAML:1.0
---
# A UR5e with the camera on its flange (docs/drivers.md). Lengths in m, angles in rad, poses as
# [tx, ty, tz, rx, ry, rz] (translation, then rotation vector).
name: ur5e
# Universal Robots' published DH table (standard DH: RotZ(q) TransZ(d) TransX(a) RotX(alpha)).
dh_a: [ 0., -0.425, -0.3922, 0., 0., 0. ]
dh_alpha: [ 1.5707963267948966, 0., 0., 1.5707963267948966, -1.5707963267948966, 0. ]
dh_d: [ 0.1625, 0., 0., 0.1333, 0.0997, 0.0996 ]
# The base 0.5521 m above the tag plane (world z points into the tag, i.e. down), turned so that at
# start_joints the camera is at the scene's desired pose [0, 0, -1, 0, 0, 0].
T_world_base: [ 0.1333, 0.4319, -0.5521, 2.221441469079183, 2.221441469079183, 0. ]
# T_flange_camera: the camera 6 cm beside the tool axis and 4 cm out, looking along it.
eMc: [ 0., 0.06, 0.04, 0., 0., 0. ]
# Every joint of the UR5e turns +-360 deg; the elbow is kept to +-180 deg (it would hit the arm).
joint_min: [ -6.283185307179586, -6.283185307179586, -3.141592653589793, -6.283185307179586, -6.283185307179586, -6.283185307179586 ]
joint_max: [ 6.283185307179586, 6.283185307179586, 3.141592653589793, 6.283185307179586, 6.283185307179586, 6.283185307179586 ]
# 180 deg/s on every joint (the UR5e's rating).
velocity_limit: [ 3.141592653589793, 3.141592653589793, 3.141592653589793, 3.141592653589793, 3.141592653589793, 3.141592653589793 ]
# Chosen, not rated: UR publishes no joint acceleration limit. 4 rad/s^2 is above what the driver's
# Cartesian limits (1 m/s^2, 2 rad/s^2) ask of the joints away from singularities, so these bind only
# near singularities and position limits.
acceleration_limit: [ 4., 4., 4., 4., 4., 4. ]
# A joint moving towards its limit slows inside this margin and stops at the limit.
limit_margin: 0.1
# Condition number of J where motion towards a singularity slows and where it stops (moveit_servo's).
singularity_slow: 17.
singularity_stop: 30.
# Damping of the least-squares inverse at singularity_stop (0 below singularity_slow).
damping: 0.05
# The home pose: wrist down, the camera looking at the tag from 1 m.
start_joints: [ 0., -1.5707963267948966, 1.5707963267948966, -1.5707963267948966, -1.5707963267948966, 0. ]

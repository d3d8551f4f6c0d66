%YAML:1.0
---
# The default scene: one tag36h11, id 0, at the world origin (the world frame is tag 0's frame:
# x right, y down, z into the tag). A camera at pose [0, 0, -1, 0, 0, 0] sees it upright, 1 m away.
camera:
  fx: 600.
  fy: 600.
  cx: 319.5
  cy: 239.5
  width: 640
  height: 480
tags:
  - { family: tag36h11, id: 0, side: 0.2, pose: [ 0., 0., 0., 0., 0., 0. ] }

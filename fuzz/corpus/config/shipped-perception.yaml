# intentguide perception configuration. Units in the key names; every key optional.
camera_to_world:              # sensor pose, world_p = T * camera_p (or matrix: 16 numbers, row-major)
  xyz_m: [0, 0, 0]
  quat_xyzw: [0, 0, 0, 1]
pass_through:                 # on the camera's depth axis z
  min_depth_m: 0
  max_depth_m: 1.5
crop:                         # box in the camera frame
  enabled: false
  min_m: [-1, -1, -1]
  max_m: [1, 1, 1]
voxel_leaf_m: 0.005           # 0: keep every point
plane:                        # RANSAC table plane
  threshold_m: 0.01
  iterations: 200
  normals: false                # SACMODEL_NORMAL_PLANE on estimated normals (slower)
  normal_neighbours: 50
  normal_weight: 0.1
  min_inliers: 500             # fewer: no table, empty scene
objects:                      # clusters above the table, inside its convex hull
  min_height_m: 0.01
  max_height_m: 0.5
  cluster_tolerance_m: 0.02
  min_points: 50
  max_points: 250000
self_filter:                  # UR5 link capsules, given the joint state
  padding_m: 0.03
tracking:
  gate_m: 0.05                 # association distance
  confirm_frames: 3            # frames before a new object is published
  hold_time_s: 0.5           # unseen this long: dropped
  smoothing: 0.5              # weight of the new position

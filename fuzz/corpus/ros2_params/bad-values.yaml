intentguide:
  ros__parameters:
    joint_names: [a, b]
    marker_rate_hz: -1
@ee_source:=camera

# intentguide_ros2_node parameters, as a ROS 2 parameter file (--params-file). Units in the
# names; every key optional. The ROS 1 node's parameters (ros/config/intentguide_node.yaml)
# under ROS 2's conventions: session keys are dotted, and nested maps are flattened with '.'.
intentguide:
  ros__parameters:
    sim: false                    # true: the project's simulated UR5 and operator publish the inputs
    config: ""                    # session YAML: "" = defaults, see config/intentguide.yaml
    perception_config: ""         # perception YAML for ~/points: "" = defaults, see config/perception.yaml
    model: ""                     # intent model (.igm) for intent.method lstm, lstm+filter or fusion-lstm ("" = the shipped EE-axis model), or trajectron ("" = models/trajectron.igm)
    frame_id: world               # world frame of the EE pose and the objects
    ee_source: topic              # topic (~/ee/pose) | joints (FK of ~/joint_states) | tf (ee_frame in frame_id)
    ee_frame: tool0               # the EE's frame on /tf, for ee_source: tf
    joint_names: [shoulder_pan_joint, shoulder_lift_joint, elbow_joint, wrist_1_joint, wrist_2_joint, wrist_3_joint]
    robot_output: joint_velocity  # joint_velocity (~/robot/joint_velocity, forward velocity controller) | twist (~/robot/twist, MoveIt Servo) | both
    marker_rate_hz: 10.0          # ~/markers (visualization_msgs/MarkerArray, RViz); 0: none
    sim_scene: training           # simulation: training | random | objects3 | objects7 | dynamic
    sim_operator: expert          # simulation: expert | novice
    sim_seed: 1
    duration: 0.0                 # s; > 0: exit after this long
    # Any session parameter, over `config`'s value, e.g.:
    intent:
      method: fusion
    shaping:
      max_force_n: 12.0

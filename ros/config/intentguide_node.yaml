# intentguide_node parameters (private, ~name). Units in the names; every key optional.
sim: false                 # true: drive the project's simulated UR5 and operator, no other node needed
config: ""                 # session YAML (rates, prediction, guidance, safety, robot, mapping): "" = defaults, see config/intentguide.yaml
                           # every key of that file is also a parameter here, '/' for '.', over the file's value
                           # (e.g. robot: {rate_hz: 500}, shaping: {max_force_n: 8}, mapping: {position_scale: 3})
perception_config: ""      # perception YAML for ~points: "" = defaults, see config/perception.yaml
model: ""                  # intent model (.igm) when the runtime config says intent.method: lstm, lstm+filter or fusion-lstm ("" = the shipped EE-axis model), or trajectron ("" = models/trajectron.igm)
frame_id: world            # world frame of EE pose, objects and markers
ee_source: topic           # topic (~ee/pose) | joints (FK of ~joint_states) | tf (frame_id -> ee_frame)
ee_frame: tool0            # EE frame for ee_source: tf
joint_names: [shoulder_pan_joint, shoulder_lift_joint, elbow_joint, wrist_1_joint, wrist_2_joint, wrist_3_joint]
robot_output: joint_velocity  # joint_velocity (~robot/joint_velocity, joint_group_vel_controller) | twist (~robot/twist, MoveIt Servo) | both
marker_rate_hz: 10.0       # RViz markers
sim_scene: training        # simulation: training | random | objects3 | objects7 | dynamic
sim_operator: expert       # simulation: expert | novice
sim_seed: 1                # simulation: seed of scenes, goals and operators

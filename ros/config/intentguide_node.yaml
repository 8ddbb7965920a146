# intentguide_node parameters (private, ~name). Units in the names; every key optional.
sim: false                 # true: drive the project's simulated UR5 and operator, no other node needed
config: ""                 # runtime YAML (prediction, guidance, safety): "" = defaults, see config/intentguide.yaml
perception_config: ""      # perception YAML for ~points: "" = defaults, see config/perception.yaml
model: ""                  # intent model (.igm) when the runtime config says intent.method: lstm; "" = the shipped EE-axis model
frame_id: world            # world frame of EE pose, objects and markers
ee_source: topic           # topic (~ee/pose) | joints (FK of ~joint_states) | tf (frame_id -> ee_frame)
ee_frame: tool0            # EE frame for ee_source: tf
joint_names: [shoulder_pan_joint, shoulder_lift_joint, elbow_joint, wrist_1_joint, wrist_2_joint, wrist_3_joint]
robot_output: joint_velocity  # joint_velocity (~robot/joint_velocity, joint_group_vel_controller) | twist (~robot/twist, MoveIt Servo) | both
robot_rate_hz: 125.0       # robot command rate (UR CB3: 125, e-series: 500)
marker_rate_hz: 10.0       # RViz markers
objects_timeout_s: 1.0     # no object list for longer: no objects, the force ramps to zero
joints_timeout_s: 0.1      # no joint state for longer: zero joint velocities
position_scale: 5.0        # robot metres per handle metre (clutch mapping)
sim_scene: training        # simulation: training | random | objects3 | objects7 | dynamic
sim_operator: expert       # simulation: expert | novice
sim_seed: 1                # simulation: seed of scenes, goals and operators

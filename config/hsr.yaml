# Toyota HSR (ROS 1) interfaces of coco_ros1_bridge and coco_fake_hsr. Every key is optional;
# the values here are the defaults (ros1_bridge/include/coco/ros1_bridge/hsr_config.h), i.e. the
# HSR's stock topics. Unknown keys are errors. Units are in the key names. See docs/hsr.md.

frames:
  map: map                       # frame of every pose published on LCM
  base: base_footprint           # robot base frame (used when pose_source: tf)
  pose_source: global_pose       # global_pose (PoseStamped on pose_topic) | tf (map -> base)
  pose_topic: /global_pose
  joint_states_topic: /hsrb/joint_states

navigation:
  action: /move_base/move        # move_base_msgs/MoveBaseAction
  send_intermediate_waypoints: false  # false: one goal = final waypoint; true: each waypoint
  timeout_s: 120.0               # when the command's timeout_s is 0
  server_wait_s: 5.0             # reject move_base if the action server is not up by then

head:
  topic: /hsrb/head_trajectory_controller/command   # trajectory_msgs/JointTrajectory
  pan_joint: head_pan_joint
  tilt_joint: head_tilt_joint
  move_time_s: 1.0               # time_from_start of the trajectory point
  tolerance_rad: 0.05
  done_when: joint_states        # joint_states (within tolerance) | time (move_time_s + settle_s)
  settle_s: 0.2
  timeout_s: 5.0
  lift_joint: arm_lift_joint     # raises the head (through the arm controller, arm.topic)
  height_per_lift: 0.5           # camera height per metre of lift joint (HSR torso: 0.5)
  lift_tolerance_m: 0.01         # camera height counted as reached [m]

arm:
  topic: /hsrb/arm_trajectory_controller/command    # trajectory_msgs/JointTrajectory
  joints: [arm_lift_joint, arm_flex_joint, arm_roll_joint, wrist_flex_joint, wrist_roll_joint]
  carry_pose: [0.0, 0.0, -1.57, -1.57, 0.0]   # [m, rad, rad, rad, rad]: the HSR "go" pose
  pick_pose: [0.25, -1.57, 0.0, 0.0, 0.0]     # arm forward at about table height
  place_pose: [0.25, -1.57, 0.0, 0.0, 0.0]
  move_time_s: 3.0

gripper:
  topic: /hsrb/gripper_controller/command           # trajectory_msgs/JointTrajectory
  joint: hand_motor_joint
  open_position: 1.2             # [rad]
  closed_position: -0.1          # [rad]
  move_time_s: 1.0
  # Pick: after the close step the hand joint (joint_states) tells whether something is held.
  # Closed on nothing the hand reaches its closed limit; at or below empty_threshold (between
  # closed and open) the pick FAILS "grasp missed: ... at -0.100 rad" and the executor replans.
  # Measure on the robot: close on nothing and on the thinnest object; put it in between.
  grasp_check: true
  empty_threshold: -0.05         # [rad]
  grasp_check_wait_s: 1.0        # wait for a joint_states with the hand joint after closing

perception:
  topic: /coco/detections        # coco_ros_msgs/DetectionArray (ros1_bridge/msg/)
  dwell_s: 1.0                   # detect: collect detections this long after the head settles
  min_confidence: 0.3
  merge_radius_m: 0.15           # same-class detections closer than this are one object
  tf_wait_s: 0.3                 # wait for tf at a detection's stamp
  tf_fallback_latest: true       # then use the latest transform (false: drop the array)
  surface_margin_m: 0.1          # surface labelling of detections
  surface_above_m: 0.4
  aim: command                   # command (head pan/tilt of the command) | target (AimHead)

bridge:
  layout_file: config/scenarios/hsr_apartment.yaml  # known layout published on COCO_WORLD
  spin_period_s: 0.01            # ros::spinOnce period (100 Hz)
  state_period_s: 0.1            # COCO_ROBOT_STATE period
  world_period_s: 1.0            # COCO_WORLD period
  master_retry_s: 2.0            # ROS master check period while it is unreachable
  pick_place_settle_s: 0.5       # wait after each arm/gripper motion beyond its move time
  subscriber_wait_s: 5.0         # a head/arm/gripper command waits this long for a subscriber

# coco_boxes_to_detections: a 2-D detector (darknet_ros) + the registered depth image ->
# coco_ros_msgs/DetectionArray in frames.map on perception.topic (docs/hsr.md, "The perception
# adapter"). Boxes are paired with the depth frame nearest their image_header stamp.
boxes:
  boxes_topic: /darknet_ros/bounding_boxes      # darknet_ros_msgs/BoundingBoxes
  object_count_topic: /darknet_ros/found_object # ObjectCount: 0 -> an empty array ("" = off)
  depth_topic: /hsrb/head_rgbd_sensor/depth_registered/image_rect_raw  # 16UC1 [mm] or 32FC1 [m]
  camera_info_topic: /hsrb/head_rgbd_sensor/depth_registered/camera_info   # K of the depth image
  sync_slop_s: 0.05              # largest stamp difference paired (boxes-depth, depth-camera_info)
  frame_buffer_s: 1.0            # depth frames kept for boxes that arrive late
  box_wait_s: 0.5                # boxes newer than every depth frame wait this long for one
  center_fraction: 0.5           # depth = median of the valid pixels of this central part, per axis
  min_valid_fraction: 0.1        # fewer valid central pixels than this fraction: box dropped
  min_depth_m: 0.2               # valid depth readings lie in [min_depth_m, max_depth_m]
  max_depth_m: 6.0
  tf_wait_s: 0.2                 # wait for map <- camera at the image stamp, else frame dropped
  stats_period_s: 30.0           # counts line: arrays, drops by reason, unknown classes
  log_throttle_s: 5.0            # the same warning at most once per this
  classes:                       # detector class -> Housekeep class; other classes are dropped
    apple: apple
    backpack: backpack
    banana: banana
    book: book
    bottle: water_bottle
    bowl: bowl
    cereal_box: cereal_box
    clock: clock
    cracker_box: cracker_box
    cup: cup
    fork: fork
    hair drier: hair_dryer
    handbag: handbag
    keyboard: keyboard
    knife: knife
    laptop: laptop
    mouse: mouse
    orange: orange
    potted plant: plant
    remote: remote_control
    scissors: scissors
    screwdriver: screwdriver
    spoon: spoon
    teddy bear: stuffed_toy
    toaster: toaster
    umbrella: umbrella
    vase: vase

# coco_rviz: the belief, particles, detections and plan as RViz topics, all in frames.map and
# latched (docs/hsr.md, "RViz"; config/rviz/coco.rviz shows them).
rviz:
  belief_topic: /coco/rviz/belief          # MarkerArray: bar + label per surface, particles, found
  detections_topic: /coco/rviz/detections  # MarkerArray: the last observation's detections
  plan_topic: /coco/rviz/plan              # nav_msgs/Path: the current plan's move_base waypoints
  plan_markers_topic: /coco/rviz/plan_markers  # MarkerArray: the next detect's view, the robot
  world_topic: /coco/rviz/world            # MarkerArray: rooms, surfaces, walls, obstacles
  memory_topic: /coco/rviz/memory          # MarkerArray: remembered objects, opacity = P(still there)
  period_s: 0.5                  # a changed topic is republished at most this often
  world_period_s: 5.0            # the layout at most this often
  object: ""                     # drawn object; "" = the plan requests' target (else the first)
  bar_max_height_m: 0.6          # bar height at probability 1 (+ bar_min_height_m)
  bar_min_height_m: 0.01
  bar_diameter_m: 0.2
  text_height_m: 0.18
  particle_size_m: 0.03
  detection_size_m: 0.1
  view_range_m: 1.5              # depth of the drawn camera frustums; 0 = camera.max_range_m

# Only coco_fake_hsr reads this (the stand-in robot of tests/ros/).
fake_hsr:
  base_speed_mps: 2.0            # 0 = jump to the goal
  base_yaw_rate_radps: 3.0
  publish_period_s: 0.02         # joint states, /global_pose, tf
  detection_period_s: 0.2        # perception topic
  camera_frame: head_rgbd_sensor_rgb_frame   # REP-103 optical frame the detections are in
  confidence: 0.9
  noise_m: 0.0                   # Gaussian position noise per axis (seeded)
  seed: 1
  held_hand_position: 0.35       # [rad] where a closing hand stops on an object
  miss_grasps: 0                 # the next N closes hold nothing (also --miss-grasps, and a
                                 # std_msgs/Int32 on /coco_fake_hsr/miss_grasps at run time)

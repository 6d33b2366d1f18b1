# ompl_grasp confined scene: a can deep in an open-top box.
# Box: inner 0.22 x 0.22 m, floor top at z = 0.50, walls up to z = 1.00; the can (h 0.14, r 0.03) stands in the
# middle, its top 0.36 m below the rim and 8 cm from every wall: the hand has to come down from above and lift
# straight up. The robot base stands on a 0.85 m pedestal 0.6 m in front of the can, like motion_bench_maker's box.
world:
  collision_objects:
    - header:
        frame_id: base_link
      id: Can
      primitives:
        - type: cylinder
          dimensions: [0.14, 0.03]
      primitive_poses:
        - position: [0.65, 0, 0.57]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: box_floor
      primitives:
        - type: box
          dimensions: [0.3, 0.3, 0.04]
      primitive_poses:
        - position: [0.65, 0, 0.48]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: wall_front
      primitives:
        - type: box
          dimensions: [0.04, 0.3, 0.54]
      primitive_poses:
        - position: [0.52, 0, 0.73]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: wall_back
      primitives:
        - type: box
          dimensions: [0.04, 0.3, 0.54]
      primitive_poses:
        - position: [0.78, 0, 0.73]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: wall_left
      primitives:
        - type: box
          dimensions: [0.22, 0.04, 0.54]
      primitive_poses:
        - position: [0.65, -0.13, 0.73]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: wall_right
      primitives:
        - type: box
          dimensions: [0.22, 0.04, 0.54]
      primitive_poses:
        - position: [0.65, 0.13, 0.73]
          orientation: [0, 0, 0, 1]

ompl_grasp:
  base_pose: [0.05, 0, 0.85, 0]
  hand_yaw: 0.0
  target: Can
  start: [0, -1.9, 0, 3.0, 0, 0, 0]  # folded, strictly inside the joint limits

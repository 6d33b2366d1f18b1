# box.yaml from KavrakiLab's motion_bench_maker (BSD-3-Clause, see LICENSE beside this file).
# The object list is unchanged; ompl_grasp added the 'ompl_grasp:' block at the end
# (robot base pose, hand yaw, target object, start configuration).
world:
  collision_objects:
    - header:
        frame_id: base_link
      id: Can1
      primitives:
        - type: cylinder
          dimensions: [0.14, 0.03]
      primitive_poses:
        - position: [0.8, 0, 0.55]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: base 
      primitives:
        - type: box
          dimensions: [0.7, 0.7, 0.04]
      primitive_poses:
        - position: [0.8, 0, 0.44]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: side_left
      primitives:
        - type: box
          dimensions: [0.7, 0.04, 0.7]
      primitive_poses:
        - position: [0.8, -0.35, 0.8]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: side_right
      primitives:
        - type: box
          dimensions: [0.7, 0.04, 0.7]
      primitive_poses:
        - position: [0.8, 0.35, 0.8]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: side_front
      primitives:
        - type: box
          dimensions: [0.04, 0.7, 0.6]
      primitive_poses:
        - position: [0.45, 0, 0.7]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: side_cap
      primitives:
        - type: box
          dimensions: [0.7, 0.7, 0.04]
      primitive_poses:
        - position: [0.9, 0, 1.35]
          orientation: [0, 0.383, 0, 0.924]
    - header:
        frame_id: base_link
      id: side_back
      primitives:
        - type: box
          dimensions: [0.04, 0.7, 0.7]
      primitive_poses:
        - position: [1.15, 0, 0.8]
          orientation: [0, 0, 0, 1]

ompl_grasp:
  # x, y, z (m), yaw (rad). The can sits 0.45 m below the top of side_front, so the base
  # stands on a high pedestal: shoulder at z 1.196, 0.6 m in front of and 0.65 m above Can1,
  # to reach down over side_front; x = 0.2 keeps the base 0.11 m clear of side_front.
  base_pose: [0.2, 0, 0.85, 0]
  hand_yaw: 0.0
  target: Can1
  start: [0, -1.9, 0, 3.0, 0, 0, 0]  # folded, strictly inside the joint limits
  robots:
    # robots/panda.urdf: 0.5 m behind Can1 on a 0.75 m pedestal, reaching over side_front
    panda: {base_pose: [0.3, 0, 0.75, 0]}
    # robots/ur5e_2f85.urdf: 0.7 m behind Can1 on a 0.9 m pedestal (lower, its elbow hits the box's rim); start: its
    # ready configuration
    ur5e: {base_pose: [0.1, 0, 0.9, 0]}

# bookshelf_small.yaml from KavrakiLab's motion_bench_maker (BSD-3-Clause, see LICENSE beside this file).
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
        - position: [0.9, 0, 1.08]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: Can2
      primitives:
        - type: cylinder
          dimensions: [0.14, 0.03]
      primitive_poses:
        - position: [0.7, 0, 1.08]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: Can3
      primitives:
        - type: cylinder
          dimensions: [0.14, 0.03]
      primitive_poses:
        - position: [0.5, 0, 1.08]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: shelf_bottom
      primitives:
        - type: box
          dimensions: [1.2, 1, 0.04]
      primitive_poses:
        - position: [1, 0, 1]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: side_left
      primitives:
        - type: box
          dimensions: [1.2, 0.04, 0.34]
      primitive_poses:
        - position: [1, -0.5, 1.15]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: side_right
      primitives:
        - type: box
          dimensions: [1.2, 0.04, 0.34]
      primitive_poses:
        - position: [1, 0.5, 1.15]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: shelf_top
      primitives:
        - type: box
          dimensions: [1.2, 1, 0.04]
      primitive_poses:
        - position: [1, 0, 1.3]
          orientation: [0, 0, 0, 1]

ompl_grasp:
  # x, y, z (m), yaw (rad). Shoulder at z 1.096, 0.65 m in front of Can3 (z 1.08),
  # facing the open front of the shelf (x = 0.4).
  base_pose: [-0.15, 0, 0.75, 0]
  hand_yaw: 0.0
  target: Can3
  start: [0, -1.9, 0, 3.0, 0, 0, 0]  # folded, strictly inside the joint limits
  robots:
    # robots/panda.urdf: 0.5 m in front of Can3, shoulder 0.1 m above it
    panda: {base_pose: [0.0, 0, 0.85, 0]}
    # robots/ur5e_2f85.urdf: the same placement; start: its ready configuration
    ur5e: {base_pose: [0.0, 0, 0.85, 0]}

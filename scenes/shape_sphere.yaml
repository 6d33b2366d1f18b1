# ompl_grasp test scene: one sphere (radius 0.04 m) standing on a table, plus a small distractor box.
# Table: top 0.8 x 1.0 x 0.04 m with its upper surface at z = 0.72 m, four 0.05 m legs.
# The robot base stands on a 0.5 m pedestal 0.65 m in front of the target, facing it (+x).
world:
  collision_objects:
    - header:
        frame_id: base_link
      id: Target
      primitives:
        - type: sphere
          dimensions: [0.04]
      primitive_poses:
        - position: [0.65, 0, 0.76]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: Distractor
      primitives:
        - type: box
          dimensions: [0.06, 0.06, 0.08]
      primitive_poses:
        - position: [0.8, 0.3, 0.76]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: table_top
      primitives:
        - type: box
          dimensions: [0.8, 1.0, 0.04]
      primitive_poses:
        - position: [0.8, 0, 0.7]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: table_leg_left_front
      primitives:
        - type: box
          dimensions: [0.05, 0.05, 0.68]
      primitive_poses:
        - position: [0.425, 0.475, 0.34]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: table_leg_right_front
      primitives:
        - type: box
          dimensions: [0.05, 0.05, 0.68]
      primitive_poses:
        - position: [0.425, -0.475, 0.34]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: table_leg_left_back
      primitives:
        - type: box
          dimensions: [0.05, 0.05, 0.68]
      primitive_poses:
        - position: [1.175, 0.475, 0.34]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: table_leg_right_back
      primitives:
        - type: box
          dimensions: [0.05, 0.05, 0.68]
      primitive_poses:
        - position: [1.175, -0.475, 0.34]
          orientation: [0, 0, 0, 1]

ompl_grasp:
  base_pose: [0.0, 0.0, 0.5, 0.0]  # x, y, z (m), yaw (rad): shoulder at z 0.846, 0.65 m from the target
  hand_yaw: 0.0
  target: Target
  start: [0, -1.9, 0, 3.0, 0, 0, 0]  # folded, strictly inside the joint limits

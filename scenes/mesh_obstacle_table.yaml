# The bundled table scene (scenes/motion_bench_maker/table.yaml, BSD-3-Clause, see the LICENSE there) with its Cube
# replaced by a mesh obstacle of ours: an L-shaped bracket (scenes/objects/l_bracket.obj), its vertical plate facing
# the robot. Everything else, and the 'ompl_grasp:' block, as in table.yaml.
world:
  collision_objects:
    - header:
        frame_id: base_link
      id: Can1
      primitives:
        - type: cylinder
          dimensions: [0.12, 0.03]
      primitive_poses:
        - position: [0.85, 0, 0.8]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: Bracket
      # a non-convex mesh obstacle (an L-shaped bracket in the 0.25 m cube the original scene's Cube filled),
      # from scenes/objects/l_bracket.obj (scripts/make_mesh_objects.py); path relative to this file
      meshes:
        - mesh_file: objects/l_bracket.obj
          scale: [1, 1, 1]
      mesh_poses:
        - position: [0.75, 0.4, 0.85]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: table_leg_left_back
      primitives:
        - type: box
          dimensions: [0.05, 0.05, 0.7]
      primitive_poses:
        - position: [1.5, 0.85, 0.35]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: table_leg_left_front
      primitives:
        - type: box
          dimensions: [0.05, 0.05, 0.7]
      primitive_poses:
        - position: [0.6, 0.85, 0.35]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: table_leg_right_back
      primitives:
        - type: box
          dimensions: [0.05, 0.05, 0.7]
      primitive_poses:
        - position: [1.5, -0.85, 0.35]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: table_leg_right_front
      primitives:
        - type: box
          dimensions: [0.05, 0.05, 0.7]
      primitive_poses:
        - position: [0.6, -0.85, 0.35]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: table_top
      primitives:
        - type: box
          dimensions: [1.2, 2, 0.04]
      primitive_poses:
        - position: [1.05, 0, 0.7]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: Object1  
      primitives:
          - type: cylinder
            dimensions: [0.35, 0.05]
      primitive_poses:
          - position: [1.35, 0, 0.85]
            orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: Object2  
      primitives:
          - type: box
            dimensions: [0.2, 0.02, 0.4]
      primitive_poses:
          - position: [1.05, -0.2, 0.9]
            orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: Object3  
      primitives:
          - type: box
            dimensions: [0.02, 0.2, 0.4]
      primitive_poses:
          - position: [0.65, 0.2, 0.9]
            orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: Object4  
      primitives:
          - type: box
            dimensions: [0.2, 0.05, 0.35]
      primitive_poses:
          - position: [0.65, -0.2, 0.9]
            orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: Object5  
      primitives:
          - type: box
            dimensions: [0.2, 0.05, 0.35]
      primitive_poses:
          - position: [1.05, 0.2, 0.9]
            orientation: [0, 0, 0, 1]

ompl_grasp:
  # x, y, z (m), yaw (rad). Shoulder at z 0.846, 0.65 m in front of Can1 (z 0.8).
  base_pose: [0.2, 0, 0.5, 0]
  hand_yaw: 0.0
  target: Can1
  start: [0, -1.9, 0, 3.0, 0, 0, 0]  # folded, strictly inside the joint limits

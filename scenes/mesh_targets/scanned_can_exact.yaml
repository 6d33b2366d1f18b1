# The primitive twin of scanned_can.yaml: the bundled table scene (scenes/motion_bench_maker/table.yaml,
# BSD-3-Clause, see the LICENSE there) with its Can1 replaced by the exact cylinder of scanned_can.yaml (the reference of the mesh-target benchmark).
# Everything else, and the 'ompl_grasp:' block (target changed), as in table.yaml.
world:
  collision_objects:
    - header:
        frame_id: base_link
      id: ExactCan
      # the exact cylinder scanned_can.obj was made from (r 0.033 m, h 0.12 m), centred 0.06 m above its bottom,
      # standing on the table top (z 0.72) where table.yaml has Can1
      primitives:
        - type: cylinder
          dimensions: [0.12, 0.033]
      primitive_poses:
        - position: [0.85, 0, 0.7805]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: Cube
      primitives:
        - type: box
          dimensions: [0.25, 0.25, 0.25]
      primitive_poses:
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
  # x, y, z (m), yaw (rad): as in table.yaml
  base_pose: [0.2, 0, 0.5, 0]
  hand_yaw: 0.0
  target: ExactCan
  start: [0, -1.9, 0, 3.0, 0, 0, 0]  # folded, strictly inside the joint limits

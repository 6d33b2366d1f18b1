# ompl_grasp confined scene: a narrow shelf compartment, open toward the robot (-x), barely wider than the hand.
# Compartment: inner width 0.20 m (side walls' inner faces at y = +-0.10), 0.40 m deep (front edge at x = 0.4,
# back wall behind), bottom board's top at z = 1.02; a can (h 0.14, r 0.03) stands 12 cm behind the front edge with
# the top board's underside 7 cm above it, so the grasp can lift only ~6 cm before it has to retreat out of the
# compartment and raise. Base and start as in motion_bench_maker/bookshelf_small.yaml (0.67 m in front of the can).
world:
  collision_objects:
    - header:
        frame_id: base_link
      id: Can
      primitives:
        - type: cylinder
          dimensions: [0.14, 0.03]
      primitive_poses:
        - position: [0.52, 0, 1.09]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: shelf_bottom
      primitives:
        - type: box
          dimensions: [0.4, 0.28, 0.04]
      primitive_poses:
        - position: [0.6, 0, 1]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: shelf_top
      primitives:
        - type: box
          dimensions: [0.4, 0.28, 0.04]
      primitive_poses:
        - position: [0.6, 0, 1.25]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: side_left
      primitives:
        - type: box
          dimensions: [0.4, 0.04, 0.29]
      primitive_poses:
        - position: [0.6, -0.12, 1.125]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: side_right
      primitives:
        - type: box
          dimensions: [0.4, 0.04, 0.29]
      primitive_poses:
        - position: [0.6, 0.12, 1.125]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: back
      primitives:
        - type: box
          dimensions: [0.04, 0.28, 0.29]
      primitive_poses:
        - position: [0.82, 0, 1.125]
          orientation: [0, 0, 0, 1]

ompl_grasp:
  base_pose: [-0.15, 0, 0.75, 0]
  hand_yaw: 0.0
  target: Can
  start: [0, -1.9, 0, 3.0, 0, 0, 0]  # folded, strictly inside the joint limits

# ompl_grasp confined scene: a cupboard with a top, sides and a back, the can near the back.
# Cupboard: open toward the robot (-x), inner width 0.50 m (y = +-0.25), 0.30 m deep (front edge at x = 0.4, the
# back's inner face at x = 0.70), bottom board's top at z = 1.02, top board's underside 0.10 m above the can. The can
# (h 0.14, r 0.03) stands at (0.62, 0.05), 5 cm from the back: the grasp reaches in under the top, lifts what it can,
# retreats out and raises. Base and start as in motion_bench_maker/bookshelf_small.yaml.
world:
  collision_objects:
    - header:
        frame_id: base_link
      id: Can
      primitives:
        - type: cylinder
          dimensions: [0.14, 0.03]
      primitive_poses:
        - position: [0.62, 0.05, 1.09]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: cupboard_bottom
      primitives:
        - type: box
          dimensions: [0.3, 0.58, 0.04]
      primitive_poses:
        - position: [0.55, 0, 1]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: cupboard_top
      primitives:
        - type: box
          dimensions: [0.3, 0.58, 0.04]
      primitive_poses:
        - position: [0.55, 0, 1.28]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: cupboard_left
      primitives:
        - type: box
          dimensions: [0.3, 0.04, 0.32]
      primitive_poses:
        - position: [0.55, -0.27, 1.14]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: cupboard_right
      primitives:
        - type: box
          dimensions: [0.3, 0.04, 0.32]
      primitive_poses:
        - position: [0.55, 0.27, 1.14]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: cupboard_back
      primitives:
        - type: box
          dimensions: [0.04, 0.58, 0.32]
      primitive_poses:
        - position: [0.72, 0, 1.14]
          orientation: [0, 0, 0, 1]

ompl_grasp:
  base_pose: [-0.15, 0, 0.75, 0]
  hand_yaw: 0.0
  target: Can
  start: [0, -1.9, 0, 3.0, 0, 0, 0]  # folded, strictly inside the joint limits

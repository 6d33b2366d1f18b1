# ompl_grasp: the sorting cell of ompl_grasp_conveyor (issue 16). Ours (no third-party data). The belt is the one of
# conveyor_moving.yaml: a static box (top at z = 0.72) running along y, 0.3 m wide, centred 0.85 m in front of the world
# origin, objects entering 0.55 m to the robot's left and moving toward -y (ompl_grasp.conveyor; the speed is
# ompl_grasp_conveyor --belt-speed). Four open bins (0.22 x 0.22 m, walls 1 cm thick, floor at z = 0.3, rim at
# z = 0.5), one per category, named bin_<category>: bin_box and bin_cylinder beside the robot toward the belt,
# bin_sphere and bin_other beside it further back. The robot stands as in motion_bench_maker/table.yaml.
world:
  collision_objects:
    - header:
        frame_id: base_link
      id: belt
      primitives:
        - type: box
          dimensions: [0.3, 2.4, 0.04]
      primitive_poses:
        - position: [0.85, 0, 0.7]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: belt_frame
      primitives:
        - type: box
          dimensions: [0.3, 2.4, 0.05]
      primitive_poses:
        - position: [0.85, 0, 0.655]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: guard_rail_far
      primitives:
        - type: box
          dimensions: [0.02, 2.4, 0.04]
      primitive_poses:
        - position: [1.01, 0, 0.74]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: bin_box
      primitives:
        - type: box
          dimensions: [0.22, 0.22, 0.01]
        - type: box
          dimensions: [0.01, 0.22, 0.2]
        - type: box
          dimensions: [0.01, 0.22, 0.2]
        - type: box
          dimensions: [0.2, 0.01, 0.2]
        - type: box
          dimensions: [0.2, 0.01, 0.2]
      primitive_poses:
        - position: [0.45, 0.45, 0.305]
          orientation: [0, 0, 0, 1]
        - position: [0.345, 0.45, 0.4]
          orientation: [0, 0, 0, 1]
        - position: [0.555, 0.45, 0.4]
          orientation: [0, 0, 0, 1]
        - position: [0.45, 0.345, 0.4]
          orientation: [0, 0, 0, 1]
        - position: [0.45, 0.555, 0.4]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: bin_cylinder
      primitives:
        - type: box
          dimensions: [0.22, 0.22, 0.01]
        - type: box
          dimensions: [0.01, 0.22, 0.2]
        - type: box
          dimensions: [0.01, 0.22, 0.2]
        - type: box
          dimensions: [0.2, 0.01, 0.2]
        - type: box
          dimensions: [0.2, 0.01, 0.2]
      primitive_poses:
        - position: [0.45, -0.45, 0.305]
          orientation: [0, 0, 0, 1]
        - position: [0.345, -0.45, 0.4]
          orientation: [0, 0, 0, 1]
        - position: [0.555, -0.45, 0.4]
          orientation: [0, 0, 0, 1]
        - position: [0.45, -0.555, 0.4]
          orientation: [0, 0, 0, 1]
        - position: [0.45, -0.345, 0.4]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: bin_sphere
      primitives:
        - type: box
          dimensions: [0.22, 0.22, 0.01]
        - type: box
          dimensions: [0.01, 0.22, 0.2]
        - type: box
          dimensions: [0.01, 0.22, 0.2]
        - type: box
          dimensions: [0.2, 0.01, 0.2]
        - type: box
          dimensions: [0.2, 0.01, 0.2]
      primitive_poses:
        - position: [-0.05, 0.5, 0.305]
          orientation: [0, 0, 0, 1]
        - position: [-0.155, 0.5, 0.4]
          orientation: [0, 0, 0, 1]
        - position: [0.055, 0.5, 0.4]
          orientation: [0, 0, 0, 1]
        - position: [-0.05, 0.395, 0.4]
          orientation: [0, 0, 0, 1]
        - position: [-0.05, 0.605, 0.4]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: bin_other
      primitives:
        - type: box
          dimensions: [0.22, 0.22, 0.01]
        - type: box
          dimensions: [0.01, 0.22, 0.2]
        - type: box
          dimensions: [0.01, 0.22, 0.2]
        - type: box
          dimensions: [0.2, 0.01, 0.2]
        - type: box
          dimensions: [0.2, 0.01, 0.2]
      primitive_poses:
        - position: [-0.05, -0.5, 0.305]
          orientation: [0, 0, 0, 1]
        - position: [-0.155, -0.5, 0.4]
          orientation: [0, 0, 0, 1]
        - position: [0.055, -0.5, 0.4]
          orientation: [0, 0, 0, 1]
        - position: [-0.05, -0.605, 0.4]
          orientation: [0, 0, 0, 1]
        - position: [-0.05, -0.395, 0.4]
          orientation: [0, 0, 0, 1]

ompl_grasp:
  # x, y, z (m), yaw (rad): shoulder at z 0.846, 0.65 m in front of the belt's centre line
  base_pose: [0.2, 0, 0.5, 0]
  hand_yaw: 0.0
  start: [0, 0, 0, 2.0, 0, 0, 0]  # the ready pose (upper arm up, forearm forward) the arm returns to after each object
  conveyor:
    belt: belt                 # objects ride on its top
    direction: [0, -1, 0]      # toward the robot's right
    entry: [0.85, 0.55, 0.72]  # m, where an object's bottom centre enters the cell
  robots:
    # robots/panda.urdf: on a 0.6 m pedestal as in motion_bench_maker/table.yaml; start: its ready configuration
    panda: {base_pose: [0.35, 0, 0.6, 0]}
    # robots/ur5e_2f85.urdf: on a 0.7 m pedestal as in motion_bench_maker/table.yaml (0.1 m/s, 6 objects, seeds 1-3:
    # 16 of 18 picked, 9 sorted in physics: the 2F-85 model lets objects slip in the carry; docs/BENCHMARKS.md)
    ur5e: {base_pose: [0.25, 0, 0.7, 0]}

# ompl_grasp test scene (written by scripts/make_polyhedron_scenes.py): the convex hull of 18 random points (seed 5), about 0.07 x 0.06 x 0.11 m, standing on a table,
# plus a small distractor box. Table and robot placement as scenes/shape_box.yaml.
world:
  collision_objects:
    - header:
        frame_id: base_link
      id: Target
      primitives:
        - type: convex_polyhedron
          vertices:
            - [0.028218, 0.029642, -0.054121]
            - [-0.036357, 0.024582, -0.054121]
            - [-0.027813, -0.029642, -0.054121]
            - [0.036357, -0.019383, -0.054121]
            - [0.015505, 0.026374, -0.041221]
            - [-0.003694, 0.027636, 0.020776]
            - [0.026775, -0.022173, 0.002786]
            - [-0.019028, 0.003661, 0.013273]
            - [-0.035370, -0.015961, -0.016173]
            - [0.027857, 0.016978, -0.028161]
            - [0.019513, -0.020639, 0.017624]
            - [-0.027419, -0.028859, 0.043019]
            - [-0.021626, -0.016036, 0.054121]
            - [0.024781, -0.011607, 0.052027]
            - [0.001458, 0.011705, -0.023643]
            - [0.029581, 0.012473, 0.052535]
            - [0.026274, -0.011038, -0.008002]
            - [-0.024671, -0.020223, -0.037607]
      primitive_poses:
        - position: [0.65, 0, 0.774121]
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
  base_pose: [0.0, 0.0, 0.5, 0.0]  # x, y, z (m), yaw (rad)
  hand_yaw: 0.0
  target: Target
  start: [0, -1.9, 0, 3.0, 0, 0, 0]  # folded, strictly inside the joint limits

# Bad input for tests/validity/test_scene.cpp: the second object's cylinder has 3 dimensions.
world:
  collision_objects:
    - header:
        frame_id: base_link
      id: Good
      primitives:
        - type: box
          dimensions: [0.1, 0.1, 0.1]
      primitive_poses:
        - position: [0.5, 0, 0.5]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: Bad
      primitives:
        - type: cylinder
          dimensions: [0.12, 0.03, 0.5]
      primitive_poses:
        - position: [0.6, 0, 0.5]
          orientation: [0, 0, 0, 1]

# BarrettHand BH8-280 on robots/wam7_bh280.urdf (format: docs/ROBOT.md). The built-in description is the same.
family: barrett
palm_link: bh_palm
grasp_frame: grasp_frame
mount_joint: bh_mount_joint         # receives the load-time hand yaw
fingers:
  - name: F1
    joints: [bh_j12, bh_j13]        # proximal, distal
    coupling: [1.0, 0.3333333333333333]
  - name: F2
    joints: [bh_j22, bh_j23]
    coupling: [1.0, 0.3333333333333333]
  - name: F3
    joints: [bh_j32, bh_j33]
    coupling: [1.0, 0.3333333333333333]
preshape:
  joints: [bh_j11]                  # spread of F1 (bh_j21 mimics it)
  values: [0.0, 1.0471975511965976, 1.5707963267948966]   # two-opposing-one, circle, T
max_opening: 0.8                    # rad: proximal joints open from 0 (travel) down to -0.8 for wide objects
breakaway: true                     # TorqueSwitch
close_speed: 2.44                   # rad/s of the proximal joints
finger_force: {min: 5, max: 10}     # N per finger contact in the squeeze test
mu: 0.5
acceleration: [10, 6, 10, 10, 20, 20, 20]        # rad/s^2 (our estimate, docs/ROBOT.md)

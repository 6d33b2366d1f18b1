# Franka Hand on robots/panda.urdf (format: docs/ROBOT.md)
family: parallel_jaw
palm_link: panda_hand
grasp_frame: grasp_frame            # G: z = approach, x = the fingers' closing axis
mount_joint: panda_hand_joint       # receives the load-time hand yaw
fingers:
  - name: left
    joints: [panda_finger_joint1]   # prismatic, 0 (closed) .. 0.04 m (open)
    close_direction: -1
  - name: right
    joints: [panda_finger_joint2]   # mimics joint1 in the URDF; closed independently here
    close_direction: -1
close_speed: 0.05                   # m/s per finger (Franka: up to 0.1 m/s opening width)
finger_force: {min: 20, max: 70}    # N: 70 N continuous grasp force
mu: 0.5
ready: [0, -0.7853981634, 0, -2.3561944902, 0, 1.5707963268, 0.7853981634]
acceleration: [15, 7.5, 10, 12.5, 15, 20, 20]   # rad/s^2 (Franka's published limits)

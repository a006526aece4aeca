# Parameters of the three skate_ros nodes (ros2 launch skate_ros skate.launch.py).
# Doubles are written with a decimal point: ROS 2 refuses 5 for a double parameter.
# The robot itself (geometry, friction, gait and balance defaults) is config/skater.yaml;
# config_file "" means that file. gait_node also takes gait.* and balance.* overrides.
sim_node:
  ros__parameters:
    config_file: ''
    physics_rate_hz: 0.0        # 0: config/skater.yaml's world.physics_rate_hz
    publish_rate_hz: 200.0       # the control sample (/skate/sensor_sample) [Hz of sim time]
    state_publish_rate_hz: 100.0  # /joint_states, /imu/data, /odom, wrenches, /tf, truth
    real_time_factor: 1.0
    gui: false
    publish_clock: true
    clock_rate_hz: 100.0        # /clock at most this often [Hz of sim time]
    step_count: 10
    lockstep: true              # wait for gait_node's answer to each sample (see README)
    lockstep_timeout_s: 0.25    # wall time [s] to wait for it before stepping on without
    gait_reset_service: /gait_node/reset   # ~/reset restarts the gait through it first

gait_node:
  ros__parameters:
    config_file: ''
    enabled: true
    sensor_sample: true         # the sample from /skate/sensor_sample (false: the standard topics)

monitor_node:
  ros__parameters:
    config_file: ''
    rate_hz: 200.0
    sensor_sample: true

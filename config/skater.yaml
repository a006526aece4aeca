# skate_ros: the parameters of the skater that are not geometry.
# The URDF (urdf/skater.urdf) plus this file are the one source of truth for the robot:
# the world, the gait and the equation-(17) model all read them. SI units, radians.
# Doubles are written with a decimal point (ROS 2 refuses 5 for a double).
robot:
  urdf: skater.urdf            # path relative to the package's urdf/ folder, or absolute

world:
  physics_rate_hz: 1000.0      # fixed physics step = 1 / physics_rate_hz [Hz]
  gravity_mps2: 9.81           # [m/s^2]
  mu_f: 0.5                    # wheel-floor friction coefficient (Coulomb, lateral) [-]
  c_rr: 0.01                   # wheels' rolling-resistance coefficient [-]
  solver_iterations: 50        # Bullet constraint-solver iterations per step [-]
  # Urethane wheels are compliant: each wheel's contact is a spring-damper (Bullet's
  # contactStiffness / contactDamping). Without it, two stiff legs on a rigid floor put the
  # whole weight on one skate and flip it to the other every few tens of ms.
  wheel_stiffness_npm: 30000.0 # contact stiffness per wheel [N/m]
  wheel_damping_nspm: 300.0    # contact damping per wheel [N s/m]
  # Bullet merges a new contact point into a cached one closer than this, and keeps a
  # point until it separates by more. Its default (0.02 m) lets a fast-rolling wheel keep
  # up to 4 points, the old ones rotated away from the bottom: the sphere then brakes and
  # grips like a patch (docs/contact.md). 0.1 m keeps one point per wheel to 3 m/s.
  contact_breaking_threshold_m: 0.1  # [m] (0, 1]

servo:
  # Leg joints are position servos (pybullet POSITION_CONTROL) limited to the URDF's
  # effort and velocity limits. The gains are Bullet's: position_gain multiplies the
  # position error, velocity_gain the velocity error, inside the motor constraint.
  position_gain: 0.3           # [-] (0, 1]
  velocity_gain: 1.0           # [-] (0, 2]

initial_pose:
  # Standing pose [rad]; joints not named are 0. The world places the robot with its
  # wheels on the floor in this pose.
  left_hip_pitch: -0.45
  left_knee_pitch: 0.9
  left_ankle_pitch: -0.45
  right_hip_pitch: -0.45
  right_knee_pitch: 0.9
  right_ankle_pitch: -0.45

sensors:
  # What the robot senses, as its parts sense it (skate_ros/sensors.py says how each is
  # modelled). The simulation applies these; the controller reads only the results.
  # model: realistic (these figures) or ideal (no noise, bias, mounting error or delay:
  # unit tests, and runs compared against them; skate run --ideal-sensors).
  model: realistic
  # IMU: a MEMS part of the Bosch BMI088 class. It reports no orientation (a raw IMU).
  imu_rate_hz: 200.0           # output rate [Hz]; physics_rate_hz / this is whole
  imu_latency_s: 0.001         # delivery after a sample's period ends [s] [0, 0.1]
  gyro_noise_density: 2.4e-4   # [rad/s/sqrt(Hz)] (0.014 deg/s/sqrt(Hz)) [0, 0.1]
  gyro_bias_radps: 0.0087      # turn-on bias, 1 sigma per axis [rad/s] (0.5 deg/s) [0, 1]
  gyro_bias_walk: 4.0e-5       # bias random walk [rad/s^2/sqrt(Hz)] [0, 0.1]
  accel_noise_density: 1.7e-3  # [m/s^2/sqrt(Hz)] (175 ug/sqrt(Hz)) [0, 1]
  accel_bias_mps2: 0.049       # turn-on bias, 1 sigma per axis [m/s^2] (5 mg) [0, 2]
  accel_bias_walk: 1.0e-3      # bias random walk [m/s^3/sqrt(Hz)] [0, 1]
  mount_rpy_deg: [0.0, 0.0, 0.0]  # the part's mounting error: roll, pitch, yaw [deg]
  # Joint encoders: 14-bit magnetic (AMS AS5047P class), read through the bus and drive.
  joint_resolution_bits: 14.0  # counts per turn = 2**bits; 0: exact [0, 24]
  joint_latency_s: 0.001       # age of a reading when read [s] [0, 0.1]
  # Foot force/torque sensors: 6-axis, ATI Mini40 class.
  wrench_force_noise_n: 0.05   # 1 sigma per axis [N] [0, 10]
  wrench_torque_noise_nm: 0.001  # 1 sigma per axis [N m] [0, 1]
  # Wheel encoders: 12-bit magnetic (AMS AS5600 class); the odometry counts whole counts.
  wheel_counts_per_rev: 4096.0 # 0: exact [0, 1e7]
  noise_scale: 1.0             # factor on every noise, bias and walk above [0, 100]

randomize:
  # Worlds off the tuned one (skate run --randomize [BAND], bench/bench_robust.py): the
  # seed draws each figure uniformly from its [low, high] (skate_ros/randomize.py). The
  # controller is not told the draw.
  nominal:
    mu_f: [0.45, 0.6]                 # wheel-floor friction [-]
    c_rr: [0.008, 0.012]              # rolling resistance [-]
    wheel_stiffness_scale: [0.7, 1.5] # factor on the wheels' contact stiffness [-]
    payload_share: [0.0, 0.045]       # mass on the torso, share of the robot's (0.2 kg) [-]
    slope_deg: [-0.3, 0.3]            # floor slope along the start heading, + uphill [deg]
    imu_mount_deg: [-0.7, 0.7]        # IMU mounting error, each of roll, pitch, yaw [deg]
    sensor_noise_scale: [0.5, 2.0]    # factor on the sensors' noise and biases [-]
  wide:
    mu_f: [0.35, 0.7]
    c_rr: [0.005, 0.02]
    wheel_stiffness_scale: [0.7, 1.5]
    payload_share: [0.0, 0.068]       # 0.3 kg
    slope_deg: [-1.0, 1.0]
    imu_mount_deg: [-1.5, 1.5]
    sensor_noise_scale: [0.5, 2.0]

gait:
  # The six-step D-shape skating gait (skate_ros/gait). Lengths [m], times [s], angles [rad].
  # The values with six digits are those two `skate tune` studies found after the wheel
  # contact was made one point (docs/contact.md; docs/tune.md has both studies).
  control_rate_hz: 200.0       # gait and balance loop rate; physics_rate_hz / this is whole
  stroke_period_s: 0.7         # one stroke = three steps of one leg; a cycle is two strokes
  ground_fraction: 0.840215    # share of a stroke the pushing skate is on the floor, (0, 1)
  push_width_m: 0.0700927      # how far the pushing skate is pushed out sideways
  push_length_m: 0.0196521     # how far back (relative to the hip) it travels in the push
  lift_height_m: 0.02          # wheel clearance at the top of the air return
  hip_height_m: 0.180128       # hip joints above the floor (leg length 0.25 m): a crouch
  stance_width_m: 0.085        # distance between the two skates' lines when together
  splay_max_rad: 0.680404      # toe-out of the pushing skate from rest
  splay_min_rad: 0.00290765    # least toe-out once the push moves (0: none; see gait.md)
  speed_margin_mps: 0.35376    # splay is set so the push can reach measured speed + this
  speed_margin_fast_mps: 0.24  # ... this from a measured speed of margin_fast_at_mps (a
  margin_fast_from_mps: 0.8    #   smoothstep from margin_fast_from_mps [m/s]): turned out
  margin_fast_at_mps: 1.0      #   further, the push drives harder at speed (docs/gait.md)
  com_inside_m: 0.0471857      # CoM inside the stance skate's line when the other lifts
  com_shift_fraction: 1.0      # share of the push over which the CoM crosses from the pushing
                               # skate's side to com_inside_m inside the stance skate's, (0, 1]
  start_ramp_s: 2.0            # the gait grows from standing to full strokes over this
  crouch_time_s: 0.5           # ... and crouches from the standing pose to hip_height_m
  push_scale_at_rest: 1.0      # each stroke's D is sized at its start: this share of full
  push_full_speed_mps: 0.290906 #   size at rest, growing to full size at this speed [m/s]
                               #   (1.0: full size from rest; see docs/gait.md)
  # Speed loop (skate_ros/gait/speed.py): the strokes' effort (0..1) is
  # speed_effort_gain times the error of the wheel odometry's speed (low-passed at
  # speed_filter_hz; the splay follows that speed too) against the target, plus an integral of that error changing at
  # speed_effort_rate per second at most (reached at an error of speed_band_mps). It
  # scales how hard a stroke pushes (the splay's speed margin) and its D, down to a least
  # size that grows with the target (set at each stroke's start): effort_min_scale of full
  # size up to effort_min_target_mps, full size from effort_full_target_mps; at 0 the
  # skater glides on both skates. At targets from effort_full_target_mps a stroke's effort
  # differs from the last stroke's by at most effort_step_max (no limit up to
  # effort_min_target_mps, the same smoothstep between; 1: no limit at all).
  target_speed_mps: 1.0        # forward speed the strokes hold [m/s]; at an effort of 1
                               # they reach about 1.08 (docs/gait.md)
  speed_effort_gain: 4.0       # [s/m]
  speed_band_mps: 0.1          # [m/s]
  speed_effort_rate: 0.5       # [1/s]
  # ... and from effort_full_target_mps (a smoothstep from effort_min_target_mps), where
  # the effort no longer sizes the D, only its push: a larger proportional part and a
  # slower integral, or the speed swings ±5 % over some 9 s (speed.py, docs/gait.md).
  speed_effort_gain_fast: 8.0  # [s/m]
  speed_effort_rate_fast: 0.2  # [1/s]
  speed_filter_hz: 0.5         # [Hz]
  effort_min_scale: 0.4        # [-]
  effort_min_target_mps: 0.6   # [m/s]
  effort_full_target_mps: 0.8  # [m/s]
  effort_step_max: 1.0         # [-]
  # Faster strokes for faster targets: a stroke lasts stroke_period_s for targets up to
  # stroke_fast_from_mps and stroke_period_fast_s from stroke_fast_target_mps (a smoothstep
  # between), set at each stroke's start; the D keeps its size, so it is pushed out faster
  # and the splay stays wider at speed. 0: off, every stroke lasts stroke_period_s. Before
  # a push waited for the stationary skate's load (balance.push_hold_share), 0.6 s strokes
  # at 1.0 m/s fell 2 of 4 seeded 30 s runs; since, 0 of 20 seeded minutes (docs/gait.md).
  # 0.5-0.55 s strokes were slower (0.47-0.59 m/s).
  stroke_period_fast_s: 0.567079 # [s]
  stroke_fast_from_mps: 0.8    # [m/s]
  stroke_fast_target_mps: 1.0  # [m/s]

balance:
  # Feedback from the IMU, joint encoders and foot contact forces (skate_ros/gait/balance.py).
  tilt_gain: 0.5               # see balance.py
  single_support_roll_gain: 0.583604 # roll feedback in single support (foot under the lean)
  tilt_filter_hz: 20.0         # low-pass on the measured tilt [Hz]
  load_share_gain: 0.0          # off: the compliant wheels share the load by themselves
  load_share_limit_m: 0.008    # largest leg-length difference the loop may use
  capture_gain: 1.19947        # landing offset per capture-point offset [-]
  heading_gain: 1.0            # rate the torso is turned back over its skate [1/s]; a
                               # returning skate lands along the commanded heading
  # Turning (a yaw-rate target: skate run --yaw-rate, /cmd_vel angular.z): the commanded
  # heading integrates the rate, at most turn_lead_limit_rad ahead of the measured one;
  # each returning skate is set down along it plus rate x turn_lead_s, at most
  # turn_landing_limit_rad round from the torso (the outer skate of the turn with
  # turn_outer_share of that, and turned by at most asin(turn_outer_shove_mps / v) at the
  # odometry's speed v), and the torso is turned back over its skate at turn_heading_gain.
  turn_heading_gain: 3.0       # [1/s]
  turn_lead_limit_rad: 0.8     # [rad]
  turn_lead_s: 1.5             # [s]
  # For targets up to turn_slow_full_mps turn_lead_s and turn_heading_gain are
  # turn_slow_boost times larger (1 from turn_slow_from_mps, a smoothstep between): a slow
  # skater's heading follows a turned skate more slowly (docs/balance.md).
  turn_slow_boost: 1.4         # [-] (1: off)
  turn_slow_full_mps: 0.4      # [m/s]
  turn_slow_from_mps: 0.5      # [m/s]
  turn_landing_limit_rad: 0.55 # [rad]
  turn_outer_share: 0.7        # [-]
  turn_outer_shove_mps: 0.06   # [m/s] (0: no such limit)
  # While turning, the pushing skate on the floor is turned toward the stationary skate's
  # heading at this rate, not held along the heading it had: after a turned landing it
  # pointed 0.3-0.4 rad further out than its splay, a plough that braked the turn.
  turn_push_align_gain: 4.0    # [1/s] (0: the pushing skate holds its heading)
  # The skater turns by its landings; gliding (the speed loop's effort at 0, above the
  # target) it made none, and a turn asked then waited up to 1.5 s.
  turn_effort_min: 0.2         # [-] least effort of a stroke while turning (0..1)
  steer_limit_rad: 0.3         # largest steering angle of the stationary skate
  lean_steer_gain: 0.5         # stance-skate steering per lateral CoM velocity [rad s/m]
  lean_steer_speed_gain: 0.5   # ... plus this much per m/s of forward speed [rad s²/m²]
  capture_min_m: 0.0140472     # lift off only with the CoM's capture point this far inside
  capture_max_m: 0.0780641     #   the stationary skate's line, and at most this far [m]
  max_wait_s: 0.5              # longest a lift-off waits for that [s]
  # In mid-push (0.2-0.9 of the ground phase) the push waits while the stationary skate
  # carries less than push_hold_share of the skates' load, at most push_hold_max_s a
  # stroke: pushed on with the body wholly on the pushing skate, the push shoved it over
  # the stationary skate at 0.3 m/s sideways (the falls at 0.8 m/s, docs/balance.md).
  push_hold_share: 0.1         # [-] (0: the push never waits)
  push_hold_max_s: 0.3         # [s]
  push_hold_from_mps: 0.3      # [m/s] only for target speeds from this
  fallen_tilt_rad: 0.6         # a run counts as fallen beyond this torso tilt
  fallen_height_m: 0.25        # ... or with the torso origin below this height

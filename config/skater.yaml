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
  # What the robot senses, as its parts sense it (skate_ros/robot/sensors.py says how each is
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
  # seed draws each figure uniformly from its [low, high] (skate_ros/sim/randomize.py). The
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
  # The six-step D-shape skating gait (skate_ros/gait). Each comment: [unit] range: meaning,
  # generated from skate_ros/gait/params.py (docs/parameters.md). Where behaviour changes
  # with the speed it follows a law (skate_ros/gait/laws.py), not a schedule.
  # -- loop
  control_rate_hz: 200.0           # [Hz] [10, 2000]: gait and balance loop rate; physics_rate_hz / this is whole
  # -- stroke
  stroke_period_s: 0.7             # [s] (0, 10]: the longest stroke (three steps of one leg; a cycle is two): targets below the design speed use it
  ground_fraction: 0.840215        # [-] (0, 1): share of a stroke the pushing skate is on the floor
  push_width_m: 0.0700927          # [m] [0, 0.15]: how far the pushing skate is pushed out sideways (full D)
  push_length_m: 0.0196521         # [m] [0, 0.1]: how far back, relative to the hip, it travels in the push
  lift_height_m: 0.02              # [m] [0, 0.08]: most wheel clearance at the top of the air return (less where the joints cannot lift so high in the air time)
  hip_height_m: 0.180128           # [m] [0.05, 0.3]: hip joints above the floor while skating (the crouch)
  stance_width_m: 0.085            # [m] [0.05, 0.3]: distance between the two skates' lines when together
  start_ramp_s: 0.5                # [s] [0, 30]: the D grows from nothing to full size over this from rest
  crouch_time_s: 0.5               # [s] [0, 30]: time to crouch from the standing pose to hip_height_m
  # -- push
  push_splay_rad: 0.17             # [rad] (0, 1.2]: design toe-out: each stroke's period and least D are set so the mean outward push speed is tan(this) times the target speed
  splay_max_rad: 0.680404          # [rad] [0, 1.2]: largest toe-out of the pushing skate (at low speed)
  speed_margin_mps: 0.45           # [m/s] [0, 5]: speed the push aims above the measured at full effort; the stroke is timed for the speed it aims at
  com_inside_m: 0.0471857          # [m] [-0.1, 0.1]: CoM inside the stance skate's line when the other lifts
  # -- speed loop
  target_speed_mps: 1.0            # [m/s] [0, 3]: forward speed the strokes hold (above it the skater glides)
  speed_effort_gain: 4.0           # [s/m] [0, 100]: the strokes' effort (0..1) per m/s of speed error where the effort sizes the whole D; divided by the lever share where it does not
  speed_effort_integral: 5.0       # [1/m] [0, 100]: the effort's integral per m/s of speed error per s, times the lever share
  effort_min_scale: 0.4            # [-] [0, 1]: a stroke's least D at the least effort above 0, share of full size (more where the design toe-out needs it)

balance:
  # Feedback from the IMU, joint encoders and foot contact forces (skate_ros/gait/balance.py),
  # the lift-off gates and the turn.
  # -- tilt
  tilt_gain: 0.5                   # [-] [0, 2]: share of the torso tilt the legs take out in double support
  single_support_roll_gain: 0.583604 # [-] [-2, 4]: roll fed back in single support, the foot moved under the lean
  # -- landing
  capture_gain: 1.19947            # [-] [0, 3]: landing offset of a returning skate per capture-point offset
  heading_gain: 2.0                # [1/s] [0, 20]: rate the torso is turned back over its skate
  steer_limit_rad: 0.3             # [rad] [0, 0.8]: largest steering angle of the stationary skate
  lean_steer_gain: 0.6             # [rad s/m] [0, 5]: stationary-skate steering per lateral CoM speed at rest, growing as (1 + v / sqrt(g L)) with the forward speed v
  # -- lift-off
  capture_min_m: 0.0140472         # [m] [-0.2, 0.2]: lift off only with the CoM's capture point this far inside the stationary skate's line (and at most a stance width inside it, where the returning skate lands)
  max_wait_s: 0.5                  # [s] [0, 2]: longest a lift-off waits for that
  push_hold_share: 0.1             # [-] [0, 1]: in mid-push the push waits while the stationary skate carries less than this share of the load (0: never)
  push_hold_max_s: 0.3             # [s] [0, 2]: longest a push waits for that, a stroke
  # -- turn
  turn_lead_limit_rad: 0.8         # [rad] [0, 1]: most the commanded heading leads the measured one
  turn_lead_s: 1.5                 # [s] [0, 5]: a landing skate is set down along the heading this far ahead at the asked rate (at least; see turn_lead_m)
  turn_lead_m: 0.75                # [m] [0, 5]: ... or as far ahead as the skater takes to roll this far at the target speed, if later; the torso then turns back over its skate faster by the same factor
  turn_heading_gain: 3.0           # [1/s] [0, 20]: rate the torso is turned back over its skate while turning
  turn_landing_limit_rad: 0.55     # [rad] [0, 1.2]: most a landing skate is set down turned from the torso
  turn_outer_shove_mps: 0.06       # [m/s] [0, 2]: most sideways speed v sin(landing turn) the turn's outer skate is set down with (0: no such limit)
  turn_push_align_gain: 4.0        # [1/s] [0, 50]: rate the pushing skate is turned to the stationary one while turning (0: it holds its heading)

fall:
  # The rule a run is judged by (skate_ros.run.runner), not the controller's.
  # -- fall
  tilt_rad: 0.6                    # [rad] (0, 3.14159]: a run has fallen beyond this torso tilt
  height_m: 0.25                   # [m] [0, 1]: ... or with the torso origin below this height

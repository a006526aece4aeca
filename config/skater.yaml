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

"""
The scripted drive of ``skate run --scenario course``: straight, left, straight, right, stop.

From rest the skater is asked for 0.5 m/s, turns 90° left at 0.3 rad/s, skates on, turns
90° right, skates on and is then asked to stop (target 0), which it is until the run ends.
Each turn lasts (π/2) / 0.3 ≈ 5.24 s, a quarter circle of radius 0.5 / 0.3 ≈ 1.67 m. The
course's targets alone (skate_ros.drive.schedule: speed and yaw rate changing at once) put it,
from the origin heading along x, at x = 12 · 0.5 + 2 · R + 12 · 0.5, y = 2 · R + 10 · 0.5
with R = 0.5 / 0.3, heading 0 again: (15.33, 8.33) m. The skater needs seconds to reach
the speed from rest and to brake, so its track lags behind that and overshoots the stop.
"""

import math

from skate_ros.drive.schedule import DriveSchedule, Segment

#: The course's cruising speed [m/s] and turn rate [rad/s].
COURSE_SPEED_MPS = 0.5
COURSE_TURN_RATE_RADPS = 0.3
#: One 90° turn at the turn rate [s].
TURN_S = (math.pi / 2.0) / COURSE_TURN_RATE_RADPS
#: Time the default course run gives the skater to stop after the last segment [s].
STOP_TIME_S = 6.0

COURSE = DriveSchedule([
    Segment(12.0, COURSE_SPEED_MPS, 0.0),                        # from rest, straight
    Segment(TURN_S, COURSE_SPEED_MPS, COURSE_TURN_RATE_RADPS),   # 90° left
    Segment(10.0, COURSE_SPEED_MPS, 0.0),                        # straight on
    Segment(TURN_S, COURSE_SPEED_MPS, -COURSE_TURN_RATE_RADPS),  # 90° right
    Segment(12.0, COURSE_SPEED_MPS, 0.0),                        # straight on
    Segment(math.inf, 0.0, 0.0),                                 # stop, to the end
])
#: The course's length [s]: when the stop target begins (about 44.5 s).
COURSE_LENGTH_S = COURSE.last_change_s
#: ``skate run --scenario course``'s default duration [s]: the course and time to stop.
COURSE_DURATION_S = COURSE_LENGTH_S + STOP_TIME_S

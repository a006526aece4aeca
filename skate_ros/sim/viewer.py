"""
A view of a run that a person can watch: pybullet's GUI, the camera following the skater.

With ``skate run --gui`` (and sim_node's ``gui``) the world opens pybullet's window. This
module makes it worth looking at: the debug panels and the synthetic-camera previews are
hidden, the camera follows the torso at about 1.2 m, the torso's trail and a heading are
drawn as debug lines, and the run is paced at real time (sim_node paces itself, by its
``real_time_factor``, and asks for no pacing here). It only looks: it reads the world's
ground truth and draws; it applies nothing to the robot.
"""

import math
import time
from typing import Optional, Sequence

import pybullet as pb

TRAIL_EVERY_S = 0.1          # a trail segment per this much sim time
TRAIL_COLOUR = (0.0, 0.45, 0.1)
HEADING_COLOUR = (0.9, 0.3, 0.1)
HEADING_LENGTH_M = 0.4


class FollowView:
    """The GUI camera and debug lines of one world (a pybullet GUI client)."""

    def __init__(self, client_id: int, distance_m: float = 1.2, yaw_deg: float = -60.0,
                 pitch_deg: float = -25.0, real_time: bool = True) -> None:
        """
        Set the GUI up for watching: panels hidden, camera at ``distance_m`` [m].

        :param client_id: the pybullet client (a GUI connection).
        :param yaw_deg: the camera's bearing about the vertical [deg] (-90: from behind).
        :param pitch_deg: the camera's elevation [deg], negative looking down.
        :param real_time: pace :meth:`update` so that sim time keeps up with wall time.
        """
        self.cid = client_id
        self.distance = distance_m
        self.yaw = yaw_deg
        self.pitch = pitch_deg
        self.real_time = real_time
        for flag in (pb.COV_ENABLE_GUI, pb.COV_ENABLE_RGB_BUFFER_PREVIEW,
                     pb.COV_ENABLE_DEPTH_BUFFER_PREVIEW,
                     pb.COV_ENABLE_SEGMENTATION_MARK_PREVIEW):
            pb.configureDebugVisualizer(flag, 0, physicsClientId=client_id)
        self._last_trail: Optional[Sequence[float]] = None
        self._last_trail_t = -math.inf
        self._heading_id = -1
        self._wall0: Optional[float] = None
        self._sim0 = 0.0

    def update(self, time_s: float, torso_position: Sequence[float],
               heading_rad: float) -> None:
        """
        Follow the torso; extend its trail; draw the commanded heading; keep real time.

        :param time_s: the world's sim time [s].
        :param torso_position: the torso's position in odom [m].
        :param heading_rad: the heading to draw in odom [rad] (REP 103: 0 along +x):
            ``skate run`` the one its yaw-rate targets command, sim_node the torso's.
        """
        c = self.cid
        x, y, z = (float(v) for v in torso_position)
        pb.resetDebugVisualizerCamera(self.distance, self.yaw, self.pitch, [x, y, z - 0.1],
                                      physicsClientId=c)
        floor = [x, y, 0.002]
        if time_s - self._last_trail_t >= TRAIL_EVERY_S:
            if self._last_trail is not None:
                pb.addUserDebugLine(self._last_trail, floor, TRAIL_COLOUR, lineWidth=3.0,
                                    physicsClientId=c)
            self._last_trail, self._last_trail_t = floor, time_s
        tip = [x + HEADING_LENGTH_M * math.cos(heading_rad),
               y + HEADING_LENGTH_M * math.sin(heading_rad), 0.002]
        self._heading_id = pb.addUserDebugLine(floor, tip, HEADING_COLOUR, lineWidth=3.0,
                                               replaceItemUniqueId=self._heading_id,
                                               physicsClientId=c)
        if self.real_time:
            self._pace(time_s)

    def clear(self) -> None:
        """Remove the trail and the heading line; start the trail and the pacing afresh."""
        pb.removeAllUserDebugItems(physicsClientId=self.cid)
        self._last_trail = None
        self._last_trail_t = -math.inf
        self._heading_id = -1
        self._wall0 = None

    def _pace(self, time_s: float) -> None:
        """Sleep until wall time has caught up with sim time since the first update."""
        now = time.perf_counter()
        if self._wall0 is None:
            self._wall0, self._sim0 = now, time_s
            return
        ahead = (time_s - self._sim0) - (now - self._wall0)
        if ahead > 0.0:
            time.sleep(ahead)

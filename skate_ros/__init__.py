"""skate_ros: a 12-DOF humanoid on inline skates, simulated in pybullet, with ROS 2 nodes."""

"""ROS 2 without rclpy: the nodes' interface, lockstep, trajectories, samples, message formats."""

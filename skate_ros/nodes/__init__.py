"""The ROS 2 (Jazzy) nodes: thin rclpy adapters over the plain-Python core."""

<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>skate_ros</name>
  <version>0.1.0</version>
  <description>
    A 12-DOF humanoid on inline skates, simulated in pybullet: the six-step D-shape
    skating gait, the equation-(17) propulsion model beside it, a command line
    (skate) and ROS 2 nodes for the simulation, the gait and the model.
  </description>
  <maintainer email="skate_ros@example.com">skate_ros developers</maintainer>
  <license>Apache-2.0</license>

  <!-- ROS 2 nodes (sim_node, gait_node, monitor_node) and their messages -->
  <exec_depend>rclpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>trajectory_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>tf2_ros_py</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>ament_index_python</exec_depend>

  <!-- launch/skate.launch.py: robot_state_publisher publishes /robot_description, RViz shows it -->
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>rviz2</exec_depend>

  <!-- The simulation core (plain Python, no rclpy) -->
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <!--
    pybullet, cma (skate tune), imufusion (the attitude filter) and mcap with
    mcap-ros2-support (skate run's run.mcap) have no rosdep key: install them with pip
    before building,
      pip install pybullet==3.2.7 cma==4.6.0 imufusion==1.3.3 mcap==1.6.0 \
        mcap-ros2-support==0.6.0
    (Ubuntu 24.04 marks its Python as externally managed: use pip's break-system-packages
    option, or a virtual environment made with system site packages.)
  -->

  <test_depend>ament_copyright</test_depend>
  <test_depend>ament_flake8</test_depend>
  <test_depend>ament_pep257</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>launch_testing</test_depend>
  <test_depend>launch_testing_ros</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>

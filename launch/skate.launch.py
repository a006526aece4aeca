"""Launch the skater: sim_node, gait_node, monitor_node and robot_state_publisher (+ RViz)."""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.conditions import IfCondition, UnlessCondition
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node
from launch_ros.parameter_descriptions import ParameterValue


def generate_launch_description() -> LaunchDescription:
    """Return the launch description; its arguments are declared below."""
    share = get_package_share_directory('skate_ros')
    with open(os.path.join(share, 'urdf', 'skater.urdf')) as f:
        urdf = f.read()
    use_sim_time = LaunchConfiguration('use_sim_time')
    params_file = LaunchConfiguration('params_file')
    single = LaunchConfiguration('single_process')
    sim_time = {'use_sim_time': ParameterValue(use_sim_time, value_type=bool)}
    gui = {'gui': ParameterValue(LaunchConfiguration('gui'), value_type=bool)}
    return LaunchDescription([
        DeclareLaunchArgument('gui', default_value='false',
                              description='open the pybullet GUI'),
        DeclareLaunchArgument('rviz', default_value='false', description='start RViz'),
        DeclareLaunchArgument('use_sim_time', default_value='true',
                              description='gait, monitor and robot_state_publisher on /clock'),
        DeclareLaunchArgument('params_file',
                              default_value=os.path.join(share, 'config', 'skate_ros.yaml'),
                              description='parameters of the three nodes'),
        DeclareLaunchArgument('single_process', default_value='true',
                              description='sim_node, gait_node and monitor_node in one '
                                          'process, one executor (all_nodes; false: one '
                                          'process each)'),
        # The simulator makes /clock, so it runs on the wall clock itself.
        Node(package='skate_ros', executable='sim_node', name='sim_node', output='screen',
             parameters=[params_file, gui], condition=UnlessCondition(single)),
        Node(package='skate_ros', executable='gait_node', name='gait_node', output='screen',
             parameters=[params_file, sim_time], condition=UnlessCondition(single)),
        Node(package='skate_ros', executable='monitor_node', name='monitor_node',
             output='screen', parameters=[params_file, sim_time],
             condition=UnlessCondition(single)),
        # The three in one process: the file's sections apply by node name; use_sim_time
        # set per node (sim_node keeps the wall clock).
        Node(package='skate_ros', executable='all_nodes', output='screen',
             parameters=[params_file, gui],
             ros_arguments=['-p', ['gait_node:use_sim_time:=', use_sim_time],
                            '-p', ['monitor_node:use_sim_time:=', use_sim_time]],
             condition=IfCondition(single)),
        Node(package='robot_state_publisher', executable='robot_state_publisher',
             output='screen', parameters=[{'robot_description': urdf}, sim_time]),
        Node(package='rviz2', executable='rviz2', output='screen',
             arguments=['-d', os.path.join(share, 'config', 'skate.rviz')],
             parameters=[sim_time], condition=IfCondition(LaunchConfiguration('rviz'))),
    ])

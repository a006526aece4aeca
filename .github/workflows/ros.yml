# The standard ROS 2 Jazzy CI for users' forks: build and test skate_ros under real ROS 2
# (the launch_testing tests run here; this machine's .ci/run runs the same under the
# prebuilt ROS 2 in ../shared/ros when it is there).
name: ros2-jazzy
on:
  push:
  pull_request:
jobs:
  build-and-test:
    runs-on: ubuntu-24.04
    steps:
      - uses: ros-tooling/setup-ros@v0.7
        with:
          required-ros-distributions: jazzy
      - name: pybullet and cma (no rosdep keys)
        run: sudo pip3 install --break-system-packages pybullet==3.2.7 cma==4.6.0
      - uses: ros-tooling/action-ros-ci@v0.4
        with:
          package-name: skate_ros
          target-ros2-distro: jazzy

# Copyright 2017 Open Source Robotics Foundation, Inc.
#
# Licensed under the Apache License, Version 2.0 (the "License");
# you may not use this file except in compliance with the License.
# You may obtain a copy of the License at
#
#     http://www.apache.org/licenses/LICENSE-2.0
#
# Unless required by applicable law or agreed to in writing, software
# distributed under the License is distributed on an "AS IS" BASIS,
# WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
# See the License for the specific language governing permissions and
# limitations under the License.

# As `ros2 pkg create --build-type ament_python` generates it (jazzy), but skipped where
# ament_flake8 (ROS 2) is not installed; test_lint.py runs the same rules there.
import pytest

main_with_errors = pytest.importorskip(
    'ament_flake8.main', reason='ament_flake8 comes with ROS 2 (rosdep installs it); '
    'test/test_lint.py runs the same flake8 rules without it').main_with_errors


@pytest.mark.flake8
@pytest.mark.linter
def test_flake8():
    rc, errors = main_with_errors(argv=[])
    assert rc == 0, \
        'Found %d code style errors / warnings:\n' % len(errors) + \
        '\n'.join(errors)

"""
Install skate_ros: with colcon on ROS 2 Jazzy, or with pip on any Python 3.10+.

Where the console scripts go:

* colcon (ament_python) runs ``setup.py install`` or, with ``--symlink-install``,
  ``setup.py develop``; ``setup.cfg`` sends the scripts to ``lib/skate_ros``, where
  ``ros2 run skate_ros <exe>`` looks for them.
* pip, building a wheel (``pip install .``, or ``pip install -e .`` through PEP 660),
  writes the scripts into the environment's ``bin/`` itself and never reads those
  ``setup.cfg`` options.
* pip's legacy paths (``setup.py develop`` for ``pip install -e .`` when setuptools and
  wheel are importable and there is no pyproject.toml, as with pip 23.2 here; ``setup.py
  install`` with pip older than 23.1 and no wheel package) would follow ``setup.cfg`` and
  hide ``skate`` in ``<prefix>/lib/skate_ros``. :class:`_Develop` and :class:`_Install`
  therefore keep ``setup.cfg``'s script folder only when colcon runs them (colcon sets
  ``COLCON=1`` for its subprocesses; set it yourself to get the ROS layout by hand);
  a folder given on the command line is always kept.
"""

import os

from setuptools import find_packages, setup
from setuptools.command.develop import develop
from setuptools.command.install import install

package_name = 'skate_ros'


def _drop_setup_cfg_option(command, section, option):
    """Forget ``command.option`` if setup.cfg's ``[section]`` set it and colcon is not running."""
    if 'COLCON' in os.environ:
        return
    source, value = command.distribution.get_option_dict(section).get(option, ('', None))
    if os.path.basename(source) == 'setup.cfg' and getattr(command, option) == value:
        setattr(command, option, None)


class _Develop(develop):
    """``setup.py develop`` that uses setup.cfg's ``script_dir`` only under colcon."""

    def finalize_options(self):
        _drop_setup_cfg_option(self, 'develop', 'script_dir')
        super().finalize_options()


class _Install(install):
    """``setup.py install`` that uses setup.cfg's ``install_scripts`` only under colcon."""

    def finalize_options(self):
        _drop_setup_cfg_option(self, 'install', 'install_scripts')
        super().finalize_options()


def _tree(folder):
    """Return data_files entries installing every file under ``folder`` into share/."""
    entries = []
    for root, dirs, files in os.walk(folder):
        dirs[:] = sorted(d for d in dirs if not d.startswith(('.', '__pycache__')))
        paths = sorted(os.path.join(root, f) for f in files
                       if not f.startswith('.') and not f.endswith(('~', '.pyc')))
        if paths:
            entries.append((os.path.join('share', package_name, root), paths))
    return entries


setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    # ROS 2 Jazzy's .msg files of the topics run.mcap holds (skate_ros/ros_io/ros2_msgdefs.py)
    package_data={package_name + '.ros_io': ['msgdefs/*/*.msg']},
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
    ] + _tree('urdf') + _tree('config') + _tree('launch'),
    python_requires='>=3.10',
    install_requires=[
        'numpy>=1.21',
        'pybullet>=3.2.5',
        'PyYAML>=5.4',
        'matplotlib>=3.5',
        'cma>=4.0',          # skate tune: CMA-ES
        'imufusion>=1.3',    # the controller's attitude (AHRS); see skate_ros/gait/attitude.py
        # skate run --out: run.mcap, the run as a ROS 2 bag (skate_ros/app/mcap_record.py),
        # written with no ROS installed: the MCAP container, and CDR with ROS 2 schemas
        'mcap>=1.2',
        'mcap-ros2-support>=0.5',
    ],
    extras_require={
        # skate tune --ray-address: evaluate on a Ray cluster
        'cluster': ['ray>=2.9'],
        # bench/bench_attitude.py: imufusion against the ahrs package's filters
        'bench': ['ahrs>=0.4'],
        'test': [
            'pytest',
            'flake8',
            'flake8-quotes',
            'flake8-import-order',
            'flake8-docstrings',
            'flake8-builtins',
            'flake8-comprehensions',
            'pydocstyle',
        ],
    },
    zip_safe=True,
    maintainer='skate_ros developers',
    maintainer_email='skate_ros@example.com',
    description='A 12-DOF humanoid on inline skates, simulated in pybullet, with ROS 2 nodes.',
    license='Apache-2.0',
    cmdclass={'develop': _Develop, 'install': _Install},
    entry_points={
        'console_scripts': [
            'skate = skate_ros.app.cli:main',
            'sim_node = skate_ros.nodes.sim_node:main',
            'gait_node = skate_ros.nodes.gait_node:main',
            'monitor_node = skate_ros.nodes.monitor_node:main',
            'all_nodes = skate_ros.nodes.all_nodes:main',
        ],
    },
)

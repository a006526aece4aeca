"""Where the package's shared files (urdf/, config/, launch/) live at run time."""

import os
from pathlib import Path
import sys

PACKAGE = 'skate_ros'


def share_dir() -> Path:
    """
    Return the folder that holds this package's ``urdf/`` and ``config/``.

    Looked up in order: the ``SKATE_ROS_SHARE`` environment variable; the source tree
    this module sits in (a checkout or an editable install); the ament index (a colcon
    install); ``<sys.prefix>/share/skate_ros`` (a plain ``pip install``).
    """
    override = os.environ.get('SKATE_ROS_SHARE')
    if override:
        return Path(override)
    source = Path(__file__).resolve().parents[2]
    if (source / 'urdf').is_dir() and (source / 'config').is_dir():
        return source
    try:
        from ament_index_python.packages import get_package_share_directory
        return Path(get_package_share_directory(PACKAGE))
    except Exception:  # not a ROS install, or the package is not indexed
        pass
    return Path(sys.prefix) / 'share' / PACKAGE


def default_config_path() -> Path:
    """Return the path of the robot's default configuration, ``config/skater.yaml``."""
    return share_dir() / 'config' / 'skater.yaml'


def urdf_path(name: str = 'skater.urdf') -> Path:
    """Return the path of a URDF given by file name (in ``urdf/``) or by absolute path."""
    path = Path(name)
    return path if path.is_absolute() else share_dir() / 'urdf' / path

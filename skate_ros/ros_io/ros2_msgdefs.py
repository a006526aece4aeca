"""
ROS 2 Jazzy message definitions as rosbag2 stores them in a bag, without ROS.

``skate_ros/ros_io/msgdefs/<package>/<Type>.msg`` are Jazzy's own ``.msg`` files (copied from
``/opt/ros/jazzy/share/<package>/msg/``) of the types that sim_node, gait_node and
monitor_node publish, and of every type their fields use. :func:`full_text` joins a
type's definition with its dependencies' in rosbag2's ``ros2msg`` encoding (rosbag2_cpp's
LocalMessageDefinitionSource, Jazzy): the type's file first, then each dependency not yet
included, depth first, in sorted order, each after a line of 80 ``=`` and a line
``MSG: <package>/<Type>``. That is the schema text MCAP readers (Foxglove,
mcap-ros2-support, rosbag2's MCAP storage) decode the messages with.
"""

from functools import lru_cache
from pathlib import Path
import re
from typing import Set, Tuple

#: Where the .msg files are, by package.
MSGDEF_DIR = Path(__file__).resolve().parent / 'msgdefs'
#: The line before each dependency's ``MSG:`` line.
DELIMITER = '=' * 80 + '\n'
#: A field's type at the start of a line (rosbag2's MSG_FIELD_TYPE_REGEX).
_FIELD_TYPE = re.compile(r'(?:^|\n)\s*([a-zA-Z0-9_/]+)(?:\[[^\]]*\])?\s+')
_PRIMITIVES = frozenset(('bool', 'byte', 'char', 'float32', 'float64', 'int8', 'uint8',
                         'int16', 'uint16', 'int32', 'uint32', 'int64', 'uint64', 'string'))


def split_type(msg_type: str) -> Tuple[str, str]:
    """
    Return (package, type) of ``pkg/msg/Type`` or ``pkg/Type``.

    :raises ValueError: for any other form of name.
    """
    parts = msg_type.split('/')
    if len(parts) == 3 and parts[1] == 'msg':
        return parts[0], parts[2]
    if len(parts) == 2:
        return parts[0], parts[1]
    raise ValueError(f'message type must be pkg/msg/Type or pkg/Type, got {msg_type!r}')


@lru_cache(maxsize=None)
def definition(msg_type: str) -> str:
    """
    Return the text of one type's ``.msg`` file, as Jazzy ships it.

    :raises KeyError: for a type the package carries no definition of.
    """
    package, name = split_type(msg_type)
    path = MSGDEF_DIR / package / f'{name}.msg'
    if not path.is_file():
        raise KeyError(f'no ROS 2 message definition of {msg_type} in {MSGDEF_DIR}')
    return path.read_text(encoding='utf-8')


def dependencies(text: str, package: str) -> Set[str]:
    """Return the non-primitive field types of a ``.msg`` text as ``pkg/Type`` names."""
    out = set()
    for m in _FIELD_TYPE.finditer(text):
        t = m.group(1)
        if t in _PRIMITIVES:
            continue
        out.add(t if '/' in t else f'{package}/{t}')
    return out


@lru_cache(maxsize=None)
def full_text(msg_type: str) -> str:
    """
    Return the complete definition of ``msg_type`` (``pkg/msg/Type``), rosbag2's ros2msg.

    :raises KeyError: when it or one of its fields' types has no definition here.
    """
    seen: Set[str] = set()

    def append(name: str) -> str:
        text = definition(name)
        out = text
        for dep in sorted(dependencies(text, split_type(name)[0])):
            if dep not in seen:
                seen.add(dep)
                out += '\n' + DELIMITER + f'MSG: {dep}\n' + append(dep)
        return out

    return append(msg_type)

"""
The ``skate`` command: the command line of the whole package.

Each subcommand is a pair of functions: ``_add_<name>_parser(sub)`` registers its
parser (and its ``_cmd_<name>`` as ``func``), and ``_cmd_<name>(args) -> int`` runs it.
To add one, write the pair and list its ``_add_<name>_parser`` in :data:`SUBCOMMANDS`.
A :class:`~skate_ros.robot.config.ConfigError` raised by a subcommand is printed as
``skate: error: <message>`` and exits with code 2, like argparse's own usage errors; a
Ctrl-C that reaches ``main`` (outside a run, which handles its own: skate_ros.app.interrupt)
prints ``skate: interrupted`` and exits with code 130.
"""

import argparse
from importlib.metadata import PackageNotFoundError, version
import json
import math
import os
import sys
from typing import Callable, List, Optional, Sequence
import xml.etree.ElementTree as ET

from skate_ros.app.commands import add_figures_parser, add_model_parser, add_run_parser
from skate_ros.app.eq17_report import add_eq17_parser
from skate_ros.app.interrupt import EXIT_INTERRUPTED
from skate_ros.robot.config import ConfigError
from skate_ros.robot.description import load_robot, Robot
from skate_ros.robot.resources import PACKAGE, share_dir
from skate_ros.ros_io.interface import add_ros_interface_parser
from skate_ros.tune.command import add_tune_parser

PROG = 'skate'


def package_version() -> str:
    """Return the installed package's version, else the one in ``package.xml``."""
    try:
        return version(PACKAGE)
    except PackageNotFoundError:
        pass
    try:
        node = ET.parse(share_dir() / 'package.xml').getroot().find('version')
    except (OSError, ET.ParseError):
        node = None
    return node.text.strip() if node is not None and node.text else 'unknown'


def _add_config_argument(parser: argparse.ArgumentParser) -> None:
    """Add ``--config PATH`` (the robot configuration, default ``config/skater.yaml``)."""
    parser.add_argument(
        '--config', metavar='PATH', default=None,
        help="robot configuration YAML (default: the package's config/skater.yaml)")


# -- skate info -----------------------------------------------------------------------------
def _add_info_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        'info', help="print the robot's summary (masses, wheels, joints and limits)",
        description="Print the robot's summary: total mass, leg length, wheels, friction, "
                    'physics rate and every joint with its limits.')
    _add_config_argument(p)
    p.add_argument('--json', action='store_true',
                   help='print the summary as one JSON object (SI units, radians)')
    p.set_defaults(func=_cmd_info)


def _cmd_info(args: argparse.Namespace) -> int:
    robot = load_robot(args.config)
    if args.json:
        print(json.dumps(robot.summary()))
    else:
        print(format_info(robot))
    return 0


def _limit(value: Optional[float]) -> str:
    if value is None or not math.isfinite(value):
        return '-'
    return f'{value:+.3f}'


def format_info(robot: Robot) -> str:
    """Return ``skate info``'s text: the robot's numbers, then a table of its joints."""
    s = robot.summary()
    rows = [
        ('total mass', f'{s["total_mass_kg"]:.3f} kg'),
        ('leg length', f'{s["leg_length_m"]:.3f} m (hip to floor, leg straight)'),
        ('wheel radius', f'{s["wheel_radius_m"]:.4f} m'),
        ('wheel mass', f'{s["wheel_mass_kg"]:.4f} kg'),
        ('wheel inertia', f'{s["wheel_inertia_kgm2"]:.3e} kg·m² (about the axle)'),
        ('wheelbase', f'{s["wheelbase_m"]:.3f} m (front to rear axle)'),
        ('μ_f', f'{s["mu_f"]:g} (wheel-floor friction)'),
        ('C_rr', f'{s["c_rr"]:g} (rolling resistance)'),
        ('physics rate', f'{s["physics_rate_hz"]:g} Hz'),
    ]
    lines = [f'{s["name"]}: {len(robot.leg_joint_names)} leg joints, '
             f'{len(robot.wheel_joint_names)} wheels',
             f'  urdf    {s["urdf"]}',
             f'  config  {s["config"]}',
             '']
    lines += [f'  {name:<14}{value}' for name, value in rows]
    joints = s['joints']
    width = max([len('joint')] + [len(j['name']) for j in joints])
    lines += ['',
              f'  {"joint":<{width}}  {"type":<10}  {"lower":>7}  {"upper":>7}  '
              f'{"effort":>7}  {"velocity":>8}',
              f'  {"":<{width}}  {"":<10}  {"[rad]":>7}  {"[rad]":>7}  '
              f'{"[N·m]":>7}  {"[rad/s]":>8}']
    for j in joints:
        lines.append(f'  {j["name"]:<{width}}  {j["type"]:<10}  {_limit(j["lower"]):>7}  '
                     f'{_limit(j["upper"]):>7}  {j["effort"]:>7.2f}  {j["velocity"]:>8.1f}')
    return '\n'.join(lines)


# -- the command ----------------------------------------------------------------------------
#: The subcommands, in the order ``skate --help`` lists them.
SUBCOMMANDS: List[Callable[[argparse._SubParsersAction], None]] = [
    _add_info_parser, add_run_parser, add_model_parser, add_figures_parser, add_tune_parser,
    add_ros_interface_parser, add_eq17_parser,
]


def build_parser() -> argparse.ArgumentParser:
    """Return the ``skate`` argument parser with every subcommand of :data:`SUBCOMMANDS`."""
    parser = argparse.ArgumentParser(
        prog=PROG,
        description='A 12-DOF humanoid on inline skates, simulated in pybullet.')
    parser.add_argument('--version', action='version',
                        version=f'%(prog)s {package_version()}')
    sub = parser.add_subparsers(dest='command', metavar='COMMAND')
    for add in SUBCOMMANDS:
        add(sub)
    return parser


def main(argv: Optional[Sequence[str]] = None) -> int:
    """Run ``skate`` with ``argv`` (default ``sys.argv[1:]``); return the exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if getattr(args, 'func', None) is None:
        parser.print_help(sys.stderr)
        return 2
    try:
        return int(args.func(args) or 0)
    except ConfigError as err:
        print(f'{PROG}: error: {err}', file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f'{PROG}: interrupted', file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:  # `skate info | head`: the reader left; say nothing more
        try:
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        except (OSError, ValueError):  # stdout has no file descriptor (captured)
            pass
        return 1


if __name__ == '__main__':
    sys.exit(main())

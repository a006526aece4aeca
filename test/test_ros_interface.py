"""
The nodes' ROS interface as plain data (skate_ros.ros_io.interface), and the README's tables of it.

Without rclpy: the description is consistent (names unique, defaults in their ranges, QoS
and types well formed, every gait and balance field a gait_node parameter), the launch
parameters file names only declared parameters with the declared types, and README.md's
topic and service tables and docs/parameters.md's table of the nodes' parameters are exactly
what ``skate ros-interface --update README.md`` writes. The launch tests check
under ROS 2 that the running nodes show these topics and services.
"""

from pathlib import Path
import re

import pytest
from skate_ros.app.cli import main
from skate_ros.gait.params import BALANCE_RANGES, GAIT_RANGES
from skate_ros.ros_io import interface
import yaml

ROOT = Path(__file__).resolve().parent.parent


def test_readme_tables_are_generated_from_the_interface():
    readme = (ROOT / 'README.md').read_text(encoding='utf-8')
    assert interface.readme_block(readme) == interface.topic_tables(), (
        "README.md's ROS tables differ from the nodes' interface: run "
        '`skate ros-interface --update README.md`')
    assert interface.PARAMETERS_BEGIN not in readme


def test_the_parameter_table_is_generated_into_docs_parameters_md():
    page = (ROOT / 'docs' / 'parameters.md').read_text(encoding='utf-8')
    assert interface.parameters_page(ROOT / 'README.md') == ROOT / 'docs' / 'parameters.md'
    block = interface.readme_block(page, interface.PARAMETERS_BEGIN, interface.PARAMETERS_END)
    assert block == interface.parameter_table(), (
        "docs/parameters.md's table of the nodes' parameters differs from the interface: "
        'run `skate ros-interface --update README.md`')


def test_skate_ros_interface_prints_the_tables(capsys):
    assert main(['ros-interface', '--markdown']) == 0
    assert capsys.readouterr().out == interface.markdown()
    assert main(['ros-interface']) == 0
    out = capsys.readouterr().out
    for node in interface.nodes():
        assert f'{node.name}: ' in out


def test_update_rewrites_only_the_blocks(tmp_path):
    readme = tmp_path / 'README.md'
    readme.write_text(f'# x\n\nbefore\n\n{interface.BEGIN}\nold table\n{interface.END}\n\nafter\n')
    page = tmp_path / 'docs' / 'parameters.md'
    page.parent.mkdir()
    page.write_text(f'# p\n\n{interface.PARAMETERS_BEGIN}\nold\n{interface.PARAMETERS_END}\nend\n')
    assert main(['ros-interface', '--update', str(readme)]) == 0
    text = readme.read_text()
    assert text.startswith('# x\n\nbefore\n\n') and text.endswith('\n\nafter\n')
    assert interface.readme_block(text) == interface.topic_tables()
    assert '| node | parameter |' not in text
    text = page.read_text()
    assert text.startswith('# p\n\n') and text.endswith('\nend\n')
    assert interface.readme_block(text, interface.PARAMETERS_BEGIN,
                                  interface.PARAMETERS_END) == interface.parameter_table()
    with pytest.raises(ValueError, match='ros-interface:begin'):
        interface.readme_block('no block here')


def test_update_writes_nothing_when_a_page_has_no_block(tmp_path, capsys):
    readme = tmp_path / 'README.md'
    readme.write_text(f'{interface.BEGIN}\nold\n{interface.END}\n')
    assert main(['ros-interface', '--update', str(readme)]) == 2
    assert 'parameters.md' in capsys.readouterr().err
    (tmp_path / 'docs').mkdir()
    (tmp_path / 'docs' / 'parameters.md').write_text('no block\n')
    assert main(['ros-interface', '--update', str(readme)]) == 2
    assert 'ros-parameters:begin' in capsys.readouterr().err
    assert readme.read_text() == f'{interface.BEGIN}\nold\n{interface.END}\n'


@pytest.mark.parametrize('node', interface.nodes(), ids=lambda n: n.name)
def test_each_node_s_description_is_consistent(node):
    names = [p.name for p in node.parameters]
    assert len(names) == len(set(names)), f'{node.name}: a parameter named twice'
    for p in node.parameters:
        assert p.description, p.name
        assert isinstance(p.default, (bool, int, float, str)), p.name
        if p.low is not None:
            assert p.low <= p.default <= p.high, f'{p.name}: default outside its range'
    topics = [t.resolved for t in node.publishes + node.subscribes]
    assert len(topics) == len(set(topics)), f'{node.name}: a topic listed twice'
    for t in node.publishes + node.subscribes:
        assert t.qos in interface.QOS, t.name
        assert re.fullmatch(r'[a-z_0-9]+/msg/[A-Z][A-Za-z0-9]+', t.msg_type), t.msg_type
    for s in node.services + node.clients:
        assert re.fullmatch(r'[a-z_0-9]+/srv/[A-Z][A-Za-z0-9]+', s.srv_type), s.srv_type


def test_every_gait_and_balance_field_is_a_gait_node_parameter():
    gait = interface.gait_node_interface()
    names = {p.name for p in gait.parameters}
    assert {f'gait.{k}' for k in GAIT_RANGES} <= names
    assert {f'balance.{k}' for k in BALANCE_RANGES} <= names
    assert gait.parameter('gait.control_rate_hz').read_only


def test_physics_rate_defaults_to_the_configuration_s():
    assert interface.SIM_NODE.parameter('physics_rate_hz').default == 0.0


def test_the_launch_parameters_file_sets_only_declared_parameters_with_their_types():
    """An undeclared name is ignored by rclpy, and 5 for a double refused: both unseen."""
    params = yaml.safe_load((ROOT / 'config' / 'skate_ros.yaml').read_text())
    by_name = {n.name: n for n in interface.nodes()}
    for node_name, section in params.items():
        node = by_name[node_name]
        for name, value in section['ros__parameters'].items():
            p = node.parameter(name)
            assert type(value) is type(p.default), (
                f'{node_name}.{name}: {value!r} in the file, {p.default!r} declared')

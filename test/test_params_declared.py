"""Each parameter is declared once (skate_ros/gait/params.py); the rest is made from it."""

from dataclasses import fields
from pathlib import Path
import re

import pytest

from skate_ros.gait import params as gp
from skate_ros.robot.config import ConfigError
from skate_ros.robot.description import load_robot

ROOT = Path(__file__).resolve().parent.parent
#: Names that mean a speed at which behaviour switches (issue 26): none may be a parameter.
BREAKPOINT = re.compile(r'(_from_mps|_full_mps|_at_mps|_target_mps)$|_fast_|_slow_|_fast$|'
                        r'_slow$')


def _yaml_leaves():
    """Return ``{(section, name): (value text, comment)}`` of the YAML's three sections."""
    out, section = {}, None
    for line in (ROOT / 'config' / 'skater.yaml').read_text(encoding='utf-8').splitlines():
        top = re.match(r'^([a-z_]+):', line)
        if top:
            section = top.group(1)
        leaf = re.match(r'^  ([a-z_0-9]+): (\S+)\s*(?:# (.*))?$', line)
        if leaf and section in gp.SECTION_CLASSES:
            out[(section, leaf.group(1))] = (leaf.group(2), leaf.group(3))
    return out


@pytest.mark.parametrize('section', sorted(gp.SECTION_CLASSES))
def test_every_parameter_has_a_range_a_unit_a_group_and_a_meaning(section):
    for f in fields(gp.SECTION_CLASSES[section]):
        m = f.metadata
        low, high, _, _ = m['range']
        assert low <= high, f.name
        assert m['unit'] and m['group'] and len(m['text']) > 10, f.name


def test_the_ranges_are_made_from_the_declarations():
    for ranges, cls in ((gp.GAIT_RANGES, gp.GaitParams), (gp.BALANCE_RANGES, gp.BalanceParams),
                        (gp.FALL_RANGES, gp.FallParams)):
        assert list(ranges) == [f.name for f in fields(cls)]
        for f in fields(cls):
            assert ranges[f.name][:4] == f.metadata['range']
            assert ranges[f.name][4].startswith(f.metadata['text'])


def test_the_yaml_holds_each_parameter_once_with_its_generated_comment():
    leaves = _yaml_leaves()
    declared = {(s, f.name) for s, cls in gp.SECTION_CLASSES.items() for f in fields(cls)}
    assert set(leaves) == declared
    for (section, name), (_, comment) in leaves.items():
        assert comment == gp.yaml_comment(section, name), f'{section}.{name}'


def test_at_most_35_tunable_parameters_and_no_speed_breakpoints():
    tunable = [n for s in ('gait', 'balance') for n in
               (f.name for f in fields(gp.SECTION_CLASSES[s]))]
    assert len(tunable) <= 35, len(tunable)
    assert [n for n in tunable if BREAKPOINT.search(n)] == []


def test_the_parameter_table_in_the_docs_is_current():
    doc = (ROOT / 'docs' / 'parameters.md').read_text(encoding='utf-8')
    assert gp.with_table(doc, gp.markdown()) == doc, (
        'docs/parameters.md differs from skate_ros/gait/params.py: run '
        '`python3 -m skate_ros.gait.params --update docs/parameters.md`')


@pytest.mark.parametrize('section, field, value, why', [
    ('gait', 'push_splay_rad', 0.0, r'\(0, 1.2\]'),
    ('gait', 'speed_margin_mps', 'fast', 'must be a number'),
    ('balance', 'turn_lead_m', -0.1, r'\[0, 5\]'),
    ('balance', 'capture_min_m', 0.5, r'\[-0.2, 0.2\]'),
    ('fall', 'tilt_rad', 0.0, r'\(0, 3.14159\]'),
    ('gait', 'stroke_period_fast_s', 0.6, 'unknown parameter'),
])
def test_a_bad_value_is_refused_naming_the_field_and_why(section, field, value, why):
    raw = {k: dict(v) if isinstance(v, dict) else v
           for k, v in load_robot().config.raw.items()}
    raw[section][field] = value
    read = {'gait': gp.gait_params, 'balance': gp.balance_params, 'fall': gp.fall_params}
    with pytest.raises(ConfigError, match=field) as err:
        read[section](raw)
    assert section in str(err.value) and re.search(why, str(err.value)), str(err.value)

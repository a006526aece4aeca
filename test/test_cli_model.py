"""
Tests of ``skate model``, run in-process through ``skate_ros.app.cli.main``.

The sanity figures (docs/equation17.md) from flags, the robot's constants as defaults (``--config``
included), and refusal of bad input: non-numbers (argparse, exit 2), non-positive mass,
radius and μ_f, and NaN or infinite values (exit 2 and a message naming the field).
"""

import json
import math
import re

import pytest

from skate_ros.app.cli import main
from skate_ros.robot.description import load_robot
from skate_ros.robot.resources import default_config_path

SANITY = ['--fp', '30', '--alpha-deg', '90', '--beta-deg', '90', '--theta-ddot', '0',
          '--mass', '3', '--mu', '0.2', '--crr', '0.01', '--inertia', '2e-6',
          '--radius', '0.02', '--g', '9.81']
TERMS = ('A', 'B', 'B_theta_ddot', 'C', 'y_ddot', 'N_s', 'F_r', 'F_fs', 'MO_t', 'N_p', 'F_fp')


def model_json(capsys, *argv: str) -> dict:
    """Run ``skate model *argv --json``; return its one strict-JSON object."""
    assert main(['model', *argv, '--json']) == 0
    out, err = capsys.readouterr()
    assert err == ''

    def refuse(name):
        raise ValueError(f'not strict JSON: {name}')
    data = json.loads(out, parse_constant=refuse)
    assert isinstance(data, dict)
    return data


def refused(capsys, *argv: str) -> str:
    """Run ``skate model *argv``; assert exit code 2 and no output; return stderr."""
    assert main(['model', *argv]) == 2
    out, err = capsys.readouterr()
    assert out == ''
    return err


# -- the sanity figures ---------------------------------------------------------

def test_sanity_figures_of_model_md(capsys):
    """M_t 3 kg, μ_f 0.2, ...: A 8.000, B 6.667e-5, C 5.788, ÿ 2.212 (the reading's rounding)."""
    d = model_json(capsys, *SANITY)
    assert set(TERMS) <= set(d)
    assert d['A'] == pytest.approx(8.000, abs=5e-4)
    assert d['B'] == pytest.approx(6.667e-5, abs=5e-9)
    assert d['C'] == pytest.approx(5.788, abs=5e-4)
    assert d['y_ddot'] == pytest.approx(2.212, abs=5e-4)
    assert d['B_theta_ddot'] == 0.0


def test_sanity_intermediate_forces_are_equations_3_to_9(capsys):
    """The intermediate forces, by hand from (3)-(9), and ÿ from the balance (11)."""
    d = model_json(capsys, *SANITY)
    m, g, mu, crr, f_p = 3.0, 9.81, 0.2, 0.01, 30.0
    n_s = m * g
    f_fs = mu * n_s
    n_p = m * g + f_p * 1.0 + crr * n_s * math.cos(math.pi / 2)
    expected = {'N_s': n_s, 'F_r': crr * n_s, 'F_fs': f_fs, 'MO_t': 2 * (0.0 - f_fs),
                'N_p': n_p, 'F_fp': mu * n_p}
    for key, value in expected.items():
        assert d[key] == pytest.approx(value, rel=1e-9, abs=1e-12), key
    balance = (d['MO_t'] + d['F_r'] + (f_p - d['F_fp']) * 1.0) / m
    assert d['y_ddot'] == pytest.approx(balance, rel=1e-12)
    assert d['inputs'] == {'fp': 30.0, 'alpha_deg': 90.0, 'beta_deg': 90.0, 'theta_ddot': 0.0}
    assert d['constants'] == {'mass_kg': 3.0, 'gravity_mps2': 9.81, 'mu_f': 0.2, 'c_rr': 0.01,
                              'wheel_inertia_kgm2': 2e-6, 'wheel_radius_m': 0.02}


def test_theta_ddot_adds_b_times_theta_ddot(capsys):
    """θ̈ = 1500 rad/s² adds B·θ̈ = 0.1 m/s² to ÿ; nothing else changes."""
    base = model_json(capsys, *SANITY)
    argv = list(SANITY)
    argv[argv.index('--theta-ddot') + 1] = '1500'
    d = model_json(capsys, *argv)
    assert d['B_theta_ddot'] == pytest.approx(base['B'] * 1500.0, rel=1e-12)
    assert d['B_theta_ddot'] == pytest.approx(0.1, rel=1e-9)
    assert d['y_ddot'] - base['y_ddot'] == pytest.approx(0.1, rel=1e-9)
    for key in ('A', 'C', 'N_p'):
        assert d[key] == base[key]


def test_text_output_lists_the_terms(capsys):
    """Without --json: one line per term, A 8, C 5.7879, ÿ 2.2121."""
    assert main(['model', *SANITY]) == 0
    out, err = capsys.readouterr()
    assert err == ''
    values = dict(re.findall(r'^\s+(\w+)\s+(\S+)', out, flags=re.M))
    assert set(TERMS) <= set(values)
    assert float(values['A']) == pytest.approx(8.0)
    assert float(values['C']) == pytest.approx(5.7879)
    assert float(values['y_ddot']) == pytest.approx(2.2121)


# -- defaults from the robot -----------------------------------------------------------------

def test_defaults_are_the_robots_constants(capsys):
    """No overrides: M_t, g, μ_f, C_rr, I and r are load_robot()'s (M_t 4.421 kg, ...)."""
    robot = load_robot()
    d = model_json(capsys)
    c = d['constants']
    assert c == {'mass_kg': robot.total_mass_kg, 'gravity_mps2': robot.gravity_mps2,
                 'mu_f': robot.mu_f, 'c_rr': robot.c_rr,
                 'wheel_inertia_kgm2': robot.wheel_inertia_kgm2,
                 'wheel_radius_m': robot.wheel_radius_m}
    assert c['mass_kg'] == pytest.approx(4.421)
    assert c['wheel_radius_m'] == pytest.approx(0.02)
    assert d['inputs'] == {'fp': 0.0, 'alpha_deg': 90.0, 'beta_deg': 90.0, 'theta_ddot': 0.0}
    # F_p = 0: A = 0, and C = μ_f·g·(3 − C_rr/μ_f) at α = β = 90°.
    assert d['A'] == 0.0
    assert d['B'] == pytest.approx(2 * c['wheel_inertia_kgm2'] / (c['mass_kg'] * 0.02))
    assert d['C'] == pytest.approx(c['mu_f'] * c['gravity_mps2'] * (3 - c['c_rr'] / c['mu_f']))
    assert d['y_ddot'] == pytest.approx(-d['C'])


def test_one_override_keeps_the_other_defaults(capsys):
    """--mass 3 changes M_t only; the rest stay the robot's."""
    robot = load_robot()
    c = model_json(capsys, '--mass', '3')['constants']
    assert c['mass_kg'] == 3.0
    assert c['mu_f'] == robot.mu_f and c['wheel_radius_m'] == robot.wheel_radius_m


def test_defaults_follow_the_config_file(capsys, tmp_path):
    """--config with μ_f 0.05 and C_rr 0.02: the model's defaults are that file's."""
    text = default_config_path().read_text()
    for key, value in (('mu_f', '0.05'), ('c_rr', '0.02')):
        text, n = re.subn(rf'(?m)^(\s*{key}:\s*)[0-9.eE+-]+', rf'\g<1>{value}', text)
        assert n == 1
    text, n = re.subn(r'(?m)^(\s*urdf:\s*)\S+', rf'\g<1>{load_robot().urdf_path}', text)
    assert n == 1
    path = tmp_path / 'other.yaml'
    path.write_text(text)
    c = model_json(capsys, '--config', str(path))['constants']
    assert c['mu_f'] == 0.05 and c['c_rr'] == 0.02
    assert c['mass_kg'] == load_robot().total_mass_kg


# -- bad input -------------------------------------------------------------------------------

@pytest.mark.parametrize('flag, value', [('--fp', 'abc'), ('--mass', 'heavy'),
                                         ('--radius', '2cm'), ('--mu', ''),
                                         ('--theta-ddot', '1,5')])
def test_non_numbers_are_argparse_errors(capsys, flag, value):
    """A non-number: argparse's usage error (SystemExit 2) naming the flag."""
    with pytest.raises(SystemExit) as exc:
        main(['model', flag, value])
    assert exc.value.code == 2
    out, err = capsys.readouterr()
    assert out == ''
    assert flag in err and 'invalid float value' in err


@pytest.mark.parametrize('flag, value, field', [
    ('--mass', '0', 'mass'), ('--mass', '-1', 'mass'), ('--radius', '0', 'radius'),
    ('--radius', '-0.02', 'radius'), ('--mu', '0', 'mu_f'), ('--mu', '-0.1', 'mu_f'),
    ('--inertia', '0', 'inertia'), ('--g', '0', 'gravity'), ('--crr', '-0.01', 'c_rr'),
])
def test_out_of_range_constants_exit_2_naming_the_field(capsys, flag, value, field):
    """Mass, radius, μ_f, I, g ≤ 0 or C_rr < 0: exit 2, 'skate: error:' naming the field."""
    err = refused(capsys, flag, value)
    assert err.startswith('skate: error:')
    assert field in err
    assert value in err or str(float(value)) in err


@pytest.mark.parametrize('flag, field', [
    ('--mass', 'mass'), ('--radius', 'radius'), ('--mu', 'mu_f'), ('--crr', 'c_rr'),
    ('--inertia', 'inertia'), ('--g', 'gravity'), ('--fp', '--fp'),
    ('--alpha-deg', '--alpha-deg'), ('--beta-deg', '--beta-deg'),
    ('--theta-ddot', '--theta-ddot'),
])
@pytest.mark.parametrize('value', ['nan', 'inf', '-inf'])
def test_non_finite_values_exit_2_naming_the_field(capsys, flag, field, value):
    """
    Non-finite values (NaN, ±inf) in any flag: exit 2, a message naming the field.

    Given as ``--flag=value``: argparse takes a lone ``-inf`` for an option.
    """
    err = refused(capsys, f'{flag}={value}')
    assert err.startswith('skate: error:')
    assert field in err
    assert 'finite' in err

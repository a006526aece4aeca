"""Tests of skate_ros.eq17.model (equation (17), read as docs/equation17.md says) and figures."""

from dataclasses import replace
import json
import math

import numpy as np
import pytest

from skate_ros.eq17.model import (
    agreement,
    consistent_y_ddot,
    Eq17Terms,
    force_balance_y_ddot,
    ModelConstants,
    paper_terms,
    rolling_y_ddot,
)


@pytest.fixture
def sanity_consts() -> ModelConstants:
    """Return the robot of docs/equation17.md's check by hand."""
    return ModelConstants(mass_kg=3.0, gravity_mps2=9.81, mu_f=0.2, c_rr=0.01,
                          wheel_inertia_kgm2=2e-6, wheel_radius_m=0.02)


# (a) The identity of docs/equation17.md: (17) equals the force balance (11) built from (3)-(9).

def test_paper_terms_equal_force_balance_for_random_inputs():
    """Equation (17) equals the force balance (11) for 1000 random inputs."""
    rng = np.random.default_rng(20240517)
    n = 1000
    mass = rng.uniform(0.5, 50.0, n)
    mu = rng.uniform(0.01, 2.0, n)
    crr = rng.uniform(0.0, 0.1, n)
    inertia = rng.uniform(1e-7, 1e-3, n)
    radius = rng.uniform(0.005, 0.2, n)
    f_p = rng.uniform(0.0, 200.0, n)
    alpha = rng.uniform(0.0, math.pi / 2, n)
    beta = rng.uniform(0.0, math.pi / 2, n)
    theta_ddot = rng.uniform(-2000.0, 2000.0, n)

    from_terms = np.empty(n)
    from_balance = np.empty(n)
    for i in range(n):
        c = ModelConstants(mass_kg=mass[i], gravity_mps2=9.81, mu_f=mu[i], c_rr=crr[i],
                           wheel_inertia_kgm2=inertia[i], wheel_radius_m=radius[i])
        from_terms[i] = paper_terms(c, f_p[i], alpha[i], beta[i], theta_ddot[i]).y_ddot
        from_balance[i] = force_balance_y_ddot(c, f_p[i], alpha[i], beta[i], theta_ddot[i])
    np.testing.assert_allclose(from_terms, from_balance, rtol=1e-12, atol=1e-12)
    # The comparison is not vacuous: the values span a wide range of signs and sizes.
    assert from_terms.min() < -1.0 and from_terms.max() > 1.0


def test_paper_terms_vectorised_equals_scalar_calls(sanity_consts):
    """Broadcast array inputs give the same numbers as scalar calls."""
    rng = np.random.default_rng(7)
    f_p = rng.uniform(0.0, 60.0, (4, 1))
    alpha = rng.uniform(0.0, math.pi / 2, (1, 5))
    terms = paper_terms(sanity_consts, f_p, alpha, 0.3, 120.0)
    assert terms.y_ddot.shape == (4, 5)
    assert terms.B.shape == (4, 5)
    for i in range(4):
        for j in range(5):
            one = paper_terms(sanity_consts, float(f_p[i, 0]), float(alpha[0, j]), 0.3, 120.0)
            assert isinstance(one.y_ddot, float)
            assert terms.y_ddot[i, j] == pytest.approx(one.y_ddot, rel=1e-14, abs=1e-14)
    np.testing.assert_allclose(
        terms.y_ddot, force_balance_y_ddot(sanity_consts, f_p, alpha, 0.3, 120.0),
        rtol=1e-12, atol=1e-12)


def test_intermediate_forces_match_equations_3_to_9(sanity_consts):
    """The intermediate forces are those of (3)-(9) in docs/equation17.md."""
    t = paper_terms(sanity_consts, 30.0, math.pi / 2, math.pi / 2, 100.0)
    w = 3.0 * 9.81
    assert t.N_s == pytest.approx(w)
    assert t.F_r == pytest.approx(0.01 * w)
    assert t.F_fs == pytest.approx(0.2 * w)
    assert t.MO_t == pytest.approx(2 * (2e-6 * 100.0 / 0.02 - 0.2 * w))
    assert t.N_p == pytest.approx(w + 30.0 + 0.01 * w * math.cos(math.pi / 2))
    assert t.F_fp == pytest.approx(0.2 * t.N_p)
    assert t.B_theta_ddot == pytest.approx(t.B * 100.0)
    assert t.y_ddot == pytest.approx(t.A + t.B_theta_ddot - t.C)


def test_as_dict_is_json_ready(sanity_consts):
    """as_dict() returns plain floats and lists that json can encode."""
    scalar = paper_terms(sanity_consts, 30.0, 1.2, 0.4, 10.0).as_dict()
    arrays = paper_terms(sanity_consts, [10.0, 20.0], 1.2, 0.4, 10.0).as_dict()
    assert set(scalar) == {'N_s', 'F_r', 'F_fs', 'MO_t', 'N_p', 'F_fp', 'A', 'B',
                           'B_theta_ddot', 'C', 'y_ddot'}
    assert all(type(v) is float for v in scalar.values())
    assert all(type(v) is list and len(v) == 2 for v in arrays.values())
    assert all(type(x) is float for v in arrays.values() for x in v)
    assert json.loads(json.dumps(scalar))['y_ddot'] == pytest.approx(scalar['y_ddot'])
    assert isinstance(paper_terms(sanity_consts, 1.0, 1.0, 1.0, 1.0), Eq17Terms)


# (b) The check by hand of docs/equation17.md.

def test_sanity_figures(sanity_consts):
    """The check by hand (docs/equation17.md): A = 8.000, B = 6.667e-5, C = 5.788, ÿ = 2.212."""
    t = paper_terms(sanity_consts, 30.0, math.pi / 2, math.pi / 2, 0.0)
    assert t.A == pytest.approx(8.000, abs=5e-4)
    assert t.B == pytest.approx(6.667e-5, rel=1e-3)
    assert t.C == pytest.approx(5.788, abs=5e-4)
    assert t.y_ddot == pytest.approx(2.212, abs=5e-4)
    assert t.B_theta_ddot == 0.0


# (c) Fig. 4: where A(α) peaks over α in [0, π].

ALPHA_GRID = np.linspace(0.0, math.pi, 200001)
GRID_STEP = ALPHA_GRID[1] - ALPHA_GRID[0]


@pytest.mark.parametrize('mu_f', [0.05, 0.1, 0.2, 0.3, 0.4, 0.5])
def test_fig4_a_peaks_at_right_angle_up_to_mu_half(sanity_consts, mu_f):
    """Fig. 4: for μ_f <= 0.5, A peaks at α = π/2."""
    a = paper_terms(replace(sanity_consts, mu_f=mu_f), 30.0, ALPHA_GRID, math.pi / 2, 0.0).A
    best = ALPHA_GRID[np.argmax(a)]
    # At μ_f = 0.5 the peak is quartic-flat (A ∝ 1/2 − ε⁴/8 at α = π/2 ± ε), so rounding
    # moves the grid's argmax by ~1e-4 rad; elsewhere the grid step is the tolerance.
    tolerance = 1e-3 if mu_f == 0.5 else GRID_STEP
    assert abs(best - math.pi / 2) <= tolerance
    a_right_angle = paper_terms(replace(sanity_consts, mu_f=mu_f), 30.0, math.pi / 2,
                                math.pi / 2, 0.0).A
    assert a.max() == pytest.approx(a_right_angle, rel=1e-12)


@pytest.mark.parametrize('mu_f', [0.55, 0.7, 1.0, 1.5, 2.0])
def test_fig4_a_peaks_where_sin_alpha_is_one_over_two_mu(sanity_consts, mu_f):
    """Fig. 4: for μ_f > 0.5, A peaks twice where sin α = 1/(2μ_f)."""
    a = paper_terms(replace(sanity_consts, mu_f=mu_f), 30.0, ALPHA_GRID, math.pi / 2, 0.0).A
    best = ALPHA_GRID[np.argmax(a)]
    assert math.sin(best) == pytest.approx(1.0 / (2.0 * mu_f), abs=2 * GRID_STEP)
    # Two symmetric peaks, both beating α = π/2.
    left = ALPHA_GRID <= math.pi / 2
    best_left = ALPHA_GRID[left][np.argmax(a[left])]
    best_right = ALPHA_GRID[~left][np.argmax(a[~left])]
    assert best_left + best_right == pytest.approx(math.pi, abs=2 * GRID_STEP)
    assert best_left < math.pi / 2 - 0.05
    a_right_angle = paper_terms(replace(sanity_consts, mu_f=mu_f), 30.0, math.pi / 2,
                                math.pi / 2, 0.0).A
    assert a.max() > a_right_angle
    assert a.max() == pytest.approx(30.0 / (4.0 * mu_f * 3.0), rel=1e-9)


# (d) Fig. 5: ÿ is linear in θ̈ with slope B.

@pytest.mark.parametrize('f_p', [0.0, 10.0, 30.0, 80.0])
def test_fig5_y_ddot_linear_in_theta_ddot_with_slope_b(sanity_consts, f_p):
    """Fig. 5: ÿ is a straight line in θ̈ of slope B = 2I/(M_t·r)."""
    theta_ddot = np.linspace(-1500.0, 1500.0, 61)
    y = paper_terms(sanity_consts, f_p, 1.1, 0.7, theta_ddot).y_ddot
    slope, intercept = np.polyfit(theta_ddot, y, 1)
    c = sanity_consts
    b = 2 * c.wheel_inertia_kgm2 / (c.mass_kg * c.wheel_radius_m)
    assert slope == pytest.approx(b, rel=1e-9)
    residual = y - (slope * theta_ddot + intercept)
    assert np.max(np.abs(residual)) < 1e-12
    t0 = paper_terms(c, f_p, 1.1, 0.7, 0.0)
    assert intercept == pytest.approx(t0.A - t0.C, abs=1e-12)


# (e) ModelConstants validation.

@pytest.mark.parametrize('field, value, message', [
    ('mass_kg', 0.0, r'mass_kg must be > 0, got 0\.0'),
    ('mass_kg', -1.0, r'mass_kg must be > 0, got -1\.0'),
    ('wheel_radius_m', 0.0, r'wheel_radius_m must be > 0'),
    ('wheel_radius_m', -0.02, r'wheel_radius_m must be > 0, got -0\.02'),
    ('mu_f', 0.0, r'mu_f must be > 0'),
    ('mu_f', -0.3, r'mu_f must be > 0'),
    ('wheel_inertia_kgm2', 0.0, r'wheel_inertia_kgm2 must be > 0'),
    ('gravity_mps2', -9.81, r'gravity_mps2 must be > 0'),
    ('c_rr', -0.01, r'c_rr must be >= 0, got -0\.01'),
    ('mass_kg', float('nan'), r'mass_kg must be finite, got nan'),
    ('mu_f', float('nan'), r'mu_f must be finite'),
    ('c_rr', float('nan'), r'c_rr must be finite'),
    ('wheel_radius_m', float('inf'), r'wheel_radius_m must be finite'),
    ('wheels_per_skate', 0, r'wheels_per_skate must be an integer >= 1'),
])
def test_model_constants_refuse_bad_values(sanity_consts, field, value, message):
    """Bad constants are refused, with the field named in the message."""
    with pytest.raises(ValueError, match=message):
        replace(sanity_consts, **{field: value})


def test_model_constants_accept_zero_rolling_resistance(sanity_consts):
    """A rolling-resistance coefficient of zero is allowed."""
    assert replace(sanity_consts, c_rr=0.0).c_rr == 0.0


# (f) The consistent model.

def test_consistent_coasting_decelerates_by_rolling_resistance(sanity_consts):
    """No push, the whole weight on one skate: ÿ = −C_rr·M·g/(M + 2I/r²)."""
    c = sanity_consts
    m, i, r = c.mass_kg, c.wheel_inertia_kgm2, c.wheel_radius_m
    expected = -c.c_rr * c.gravity_mps2 * m / (m + 2 * i / r ** 2)
    coasting = consistent_y_ddot(c, 0.0, m * c.gravity_mps2)
    assert coasting == pytest.approx(expected, rel=1e-12)
    # Different from the bare −C_rr·g: the stationary wheels' spin inertia shows.
    assert expected != pytest.approx(-c.c_rr * c.gravity_mps2, rel=1e-4)


def test_consistent_push_keeps_its_sign_and_resists_only_the_stationary_load(sanity_consts):
    """
    The push's part along travel passes whole, a backward one brakes; C_rr on N_s only.

    A push of +3 N and of −3 N along travel move ÿ by ±3 N/(M + 2I/r²); with a third of
    the weight on the stationary skate the resistance is a third of the whole weight's.
    """
    c = sanity_consts
    m_eff = c.mass_kg + 2 * c.wheel_inertia_kgm2 / c.wheel_radius_m ** 2
    weight = c.mass_kg * c.gravity_mps2
    coast = consistent_y_ddot(c, 0.0, weight)
    forward = consistent_y_ddot(c, 3.0, weight)
    backward = consistent_y_ddot(c, -3.0, weight)
    assert forward - coast == pytest.approx(3.0 / m_eff, rel=1e-12)
    assert backward - coast == pytest.approx(-3.0 / m_eff, rel=1e-12)
    third = consistent_y_ddot(c, 0.0, weight / 3)
    assert third == pytest.approx(coast / 3, rel=1e-12)
    arr = consistent_y_ddot(c, np.array([0.0, 3.0]), weight)
    np.testing.assert_allclose(arr, [coast, forward], rtol=1e-14)


def test_consistent_counts_the_stationary_skates_wheels(sanity_consts):
    """The effective mass counts the stationary skate's wheels_per_skate wheels."""
    c3 = replace(sanity_consts, wheels_per_skate=3)
    m_eff = c3.mass_kg + 3 * c3.wheel_inertia_kgm2 / c3.wheel_radius_m ** 2
    expected = (10.0 - c3.c_rr * 20.0) / m_eff
    assert consistent_y_ddot(c3, 10.0, 20.0) == pytest.approx(expected, rel=1e-12)


def test_rolling_y_ddot_is_radius_times_theta_ddot(sanity_consts):
    """Rolling without slip gives ÿ = r·θ̈."""
    assert rolling_y_ddot(sanity_consts, 50.0) == pytest.approx(0.02 * 50.0, rel=1e-15)
    theta_ddot = np.array([-100.0, 0.0, 3.0])
    np.testing.assert_allclose(rolling_y_ddot(sanity_consts, theta_ddot),
                               0.02 * theta_ddot, rtol=1e-15)


# (g) agreement().

def test_agreement_identical_arrays():
    """Identical series: rmse 0, bias 0, correlation 1."""
    y = np.sin(np.linspace(0.0, 6.0, 50))
    result = agreement(y, y.copy())
    assert result['samples'] == 50
    assert result['rmse_mps2'] == 0.0
    assert result['bias_mps2'] == 0.0
    assert result['correlation'] == pytest.approx(1.0, abs=1e-12)


def test_agreement_drops_non_finite_pairs():
    """Pairs with a NaN or inf on either side are dropped."""
    model = np.array([1.0, np.nan, 3.0, 4.0, np.inf, 6.0])
    measured = np.array([1.0, 2.0, np.nan, 4.0, 5.0, 6.5])
    result = agreement(model, measured)
    assert result['samples'] == 3
    assert result['bias_mps2'] == pytest.approx(-0.5 / 3)
    assert result['rmse_mps2'] == pytest.approx(math.sqrt(0.25 / 3))
    assert result['correlation'] is not None
    assert math.isfinite(result['correlation'])


def test_agreement_known_offset():
    """A constant offset shows as bias and rmse equal to it."""
    measured = np.linspace(-2.0, 3.0, 40)
    result = agreement(measured + 0.75, measured)
    assert result['bias_mps2'] == pytest.approx(0.75, rel=1e-12)
    assert result['rmse_mps2'] == pytest.approx(0.75, rel=1e-12)
    assert result['correlation'] == pytest.approx(1.0, abs=1e-12)
    anti = agreement(-measured, measured)
    assert anti['correlation'] == pytest.approx(-1.0, abs=1e-12)


def test_agreement_correlation_undefined_cases():
    """Correlation is None for < 3 samples or zero variance."""
    assert agreement([1.0, 2.0], [1.0, 3.0])['correlation'] is None
    constant = agreement([0.1, 0.1, 0.1, 0.1], [1.0, 2.0, 3.0, 4.0])
    assert constant['correlation'] is None
    assert constant['samples'] == 4
    empty = agreement([np.nan], [1.0])
    assert empty == {'samples': 0, 'rmse_mps2': None, 'bias_mps2': None, 'correlation': None}
    json.dumps(constant)
    with pytest.raises(ValueError, match='same shape'):
        agreement([1.0, 2.0, 3.0], [1.0, 2.0])


# (h) Figures.

def test_fig4_writes_png(sanity_consts, tmp_path, drawn_png):
    """fig4_a_over_alpha writes, where asked, a PNG with its curves drawn."""
    from skate_ros.app.figures import fig4_a_over_alpha
    path = fig4_a_over_alpha(sanity_consts, tmp_path / 'fig4.png')
    assert path.parent == tmp_path
    drawn_png(path)


def test_fig5_writes_png(sanity_consts, tmp_path, drawn_png):
    """fig5_y_ddot_over_theta_ddot writes, where asked, a PNG with its lines drawn."""
    from skate_ros.app.figures import fig5_y_ddot_over_theta_ddot
    path = fig5_y_ddot_over_theta_ddot(sanity_consts, str(tmp_path / 'fig5.png'))
    assert path.parent == tmp_path
    drawn_png(path)

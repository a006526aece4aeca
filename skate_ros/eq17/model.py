"""
Equation (17) of the skating-biped paper as docs/equation17.md reads it, and a consistent model.

Plain numpy; no ROS, no pybullet.  Every function is vectorised over numpy
broadcasting: the force and angle arguments may be floats or arrays of any
compatible shapes.  Units are SI throughout and angles are in radians.

Frames: the paper's Y axis (the direction of travel) is the ROS / REP 103
**x** axis of the ``odom`` frame, and the paper's X axis (sideways) is ROS
**y**.  The symbol ``y_ddot`` (the paper's ÿ) is therefore the robot's
acceleration along ROS x, in m/s².

Paper symbols (docs/equation17.md):

* ``f_p`` -- F_p, magnitude of the horizontal ground reaction force on the
  pushing skate, N.
* ``alpha`` -- α, angle in the ground plane between that force and the pushing
  skate's long axis, rad (in [0, π/2]).
* ``beta`` -- β, angle in the ground plane between the pushing skate's long
  axis and the direction of travel, rad (in [0, π/2]).
* ``theta_ddot`` -- θ̈, mean angular acceleration of the stationary skate's
  wheels, rad/s², positive when rolling forward.

The project's reading (docs/equation17.md) is the specification: where the printed
paper disagrees with itself (the typos in (19) and the leading minus of (20)), that
reading is followed.
"""

from dataclasses import dataclass, fields
import math
from typing import Dict, Optional, Union

import numpy as np
from numpy.typing import ArrayLike

ArrayOrFloat = Union[float, np.ndarray]


@dataclass(frozen=True)
class ModelConstants:
    """
    Constant robot and floor parameters of the paper's force model.

    All values in SI units.  ``mass_kg`` is M_t (total robot mass),
    ``gravity_mps2`` is g, ``mu_f`` the wheel-floor friction coefficient μ_f,
    ``c_rr`` the wheels' rolling-resistance coefficient C_rr,
    ``wheel_inertia_kgm2`` one wheel's moment of inertia I about its axle,
    ``wheel_radius_m`` the wheel radius r and ``wheels_per_skate`` the number
    of wheels on each of the two skates (the paper's robot has two).

    Raises ValueError, naming the field and its value, when a value is not
    finite or out of range.
    """

    mass_kg: float
    gravity_mps2: float
    mu_f: float
    c_rr: float
    wheel_inertia_kgm2: float
    wheel_radius_m: float
    wheels_per_skate: int = 2

    def __post_init__(self) -> None:
        """Validate every field; raise ValueError naming the offending one."""
        positive = ('mass_kg', 'gravity_mps2', 'mu_f', 'wheel_inertia_kgm2', 'wheel_radius_m')
        for name in positive + ('c_rr',):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float, np.number)):
                raise ValueError(f'{name} must be a real number, got {value!r}')
            if not math.isfinite(float(value)):
                raise ValueError(f'{name} must be finite, got {value!r}')
        for name in positive:
            value = getattr(self, name)
            if not value > 0.0:
                raise ValueError(f'{name} must be > 0, got {value!r}')
        if not self.c_rr >= 0.0:
            raise ValueError(f'c_rr must be >= 0, got {self.c_rr!r}')
        n = self.wheels_per_skate
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
            raise ValueError(f'wheels_per_skate must be an integer >= 1, got {n!r}')


@dataclass(frozen=True)
class Eq17Terms:
    """
    The paper's intermediate forces (3)-(9) and the terms of equation (17).

    Forces in N: ``N_s`` (normal force, stationary skate), ``F_r`` (rolling
    resistance), ``F_fs`` (sliding friction charged to the stationary skate),
    ``MO_t`` (the wheels' "momentum force"), ``N_p`` (normal force, pushing
    skate), ``F_fp`` (friction on the pushing skate).

    Terms of (17): ``A`` (m/s²), ``B`` (m, so that B·θ̈ is in m/s²),
    ``B_theta_ddot`` (B·θ̈, m/s²), ``C`` (m/s²) and ``y_ddot`` = A + B·θ̈ − C
    (m/s², along ROS x).  Each is a float for scalar inputs, otherwise a numpy
    array of the inputs' broadcast shape.
    """

    N_s: ArrayOrFloat
    F_r: ArrayOrFloat
    F_fs: ArrayOrFloat
    MO_t: ArrayOrFloat
    N_p: ArrayOrFloat
    F_fp: ArrayOrFloat
    A: ArrayOrFloat
    B: ArrayOrFloat
    B_theta_ddot: ArrayOrFloat
    C: ArrayOrFloat
    y_ddot: ArrayOrFloat

    def as_dict(self) -> Dict[str, Union[float, list]]:
        """
        Return the terms as plain Python floats or (nested) lists.

        The result is ready for ``json.dumps`` (non-finite values stay float
        NaN / inf, which strict JSON does not allow).
        """
        out: Dict[str, Union[float, list]] = {}
        for field in fields(self):
            value = np.asarray(getattr(self, field.name), dtype=float)
            out[field.name] = float(value) if value.ndim == 0 else value.tolist()
        return out


def _as_float_arrays(*values: ArrayLike) -> tuple:
    """Return the values as float arrays and their common broadcast shape."""
    arrays = tuple(np.asarray(v, dtype=float) for v in values)
    shape = np.broadcast_shapes(*(a.shape for a in arrays))
    return arrays, shape


def _shaped(value: ArrayLike, shape: tuple) -> ArrayOrFloat:
    """Return a float for an empty shape, else a fresh array broadcast to ``shape``."""
    if shape == ():
        return float(np.asarray(value, dtype=float))
    return np.array(np.broadcast_to(value, shape), dtype=float)


def paper_terms(
    consts: ModelConstants,
    f_p: ArrayLike,
    alpha: ArrayLike,
    beta: ArrayLike,
    theta_ddot: ArrayLike,
) -> Eq17Terms:
    """
    Compute the paper's equation (17), ÿ = A + B·θ̈ − C, term by term.

    Inputs: ``f_p`` F_p in N, ``alpha`` α and ``beta`` β in rad,
    ``theta_ddot`` θ̈ in rad/s² (see the module docstring); they broadcast.

    Closed forms, as docs/equation17.md fixes them (n = ``consts.wheels_per_skate``,
    the paper's "2" of equation (6), "because we have two wheels on each
    foot"; with the default n = 2 these are that reading's formulas verbatim)::

        A = F_p·(sin α − μ_f·sin²α) / M_t                    (18)
        B = n·I / (M_t·r)                                    (19)
        C = μ_f·g·(n − C_rr/μ_f + sin α + C_rr·cos β·sin α)  (20), no leading minus
        ÿ = A + B·θ̈ − C                                      (17)

    The intermediate forces (3)-(9) are returned alongside; substituting them
    into the force balance (11) gives the same ÿ (see
    :func:`force_balance_y_ddot`).  The model assumes, as the paper does, that
    the stationary skate carries the whole weight and slides (friction
    n·μ_f·M_t·g charged against the motion) while its wheels also spin.
    """
    (f_p, alpha, beta, theta_ddot), shape = _as_float_arrays(f_p, alpha, beta, theta_ddot)
    m = consts.mass_kg
    g = consts.gravity_mps2
    mu = consts.mu_f
    crr = consts.c_rr
    n = consts.wheels_per_skate
    inertia = consts.wheel_inertia_kgm2
    r = consts.wheel_radius_m
    sin_a = np.sin(alpha)

    n_s = m * g
    f_r = crr * n_s
    f_fs = mu * n_s
    mo_t = n * (inertia * theta_ddot / r - f_fs)
    n_p = m * g + f_p * sin_a + f_r * np.cos(beta)
    f_fp = mu * n_p

    a = f_p * (sin_a - mu * sin_a * sin_a) / m
    b = n * inertia / (m * r)
    b_theta_ddot = b * theta_ddot
    c = mu * g * (n - crr / mu + sin_a + crr * np.cos(beta) * sin_a)
    y_ddot = a + b_theta_ddot - c

    return Eq17Terms(
        N_s=_shaped(n_s, shape),
        F_r=_shaped(f_r, shape),
        F_fs=_shaped(f_fs, shape),
        MO_t=_shaped(mo_t, shape),
        N_p=_shaped(n_p, shape),
        F_fp=_shaped(f_fp, shape),
        A=_shaped(a, shape),
        B=_shaped(b, shape),
        B_theta_ddot=_shaped(b_theta_ddot, shape),
        C=_shaped(c, shape),
        y_ddot=_shaped(y_ddot, shape),
    )


def force_balance_y_ddot(
    consts: ModelConstants,
    f_p: ArrayLike,
    alpha: ArrayLike,
    beta: ArrayLike,
    theta_ddot: ArrayLike,
) -> ArrayOrFloat:
    """
    Compute ÿ (m/s², along ROS x) from the paper's force balance (11) directly.

    Builds the forces (3)-(9) and solves
    M_t·ÿ = MO_t + F_r + (F_p − F_fp)·sin α, without the condensed terms
    A, B, C.  Same inputs and units as :func:`paper_terms`; this is an
    independent path, so that a test can show ``paper_terms(...).y_ddot``
    equals it to rounding.
    """
    (f_p, alpha, beta, theta_ddot), shape = _as_float_arrays(f_p, alpha, beta, theta_ddot)
    m = consts.mass_kg
    g = consts.gravity_mps2
    n_s = m * g                                                    # (3), (4)
    f_r = consts.c_rr * n_s                                        # (3)
    f_fs = consts.mu_f * n_s                                       # (4)
    mo_t = consts.wheels_per_skate * (
        consts.wheel_inertia_kgm2 * theta_ddot / consts.wheel_radius_m - f_fs)  # (6)
    n_p = m * g + f_p * np.sin(alpha) + f_r * np.cos(beta)         # (8)
    f_fp = consts.mu_f * n_p                                       # (8)
    y_ddot = (mo_t + f_r + (f_p - f_fp) * np.sin(alpha)) / m       # (11)
    return _shaped(y_ddot, shape)


def consistent_y_ddot(
    consts: ModelConstants,
    push_along_travel: ArrayLike,
    stationary_load: ArrayLike,
) -> ArrayOrFloat:
    """
    Compute ÿ (m/s², along the travel direction) from a physically consistent rolling model.

    The physically consistent model beside the paper's (docs/equation17.md)::

        ÿ = (F_t − C_rr·N_s) / (M_t + n·I/r²)

    with n = ``consts.wheels_per_skate``. Inputs (they broadcast):

    * ``push_along_travel`` F_t [N]: the pushing skate's horizontal contact force's part
      along the direction of travel, with its sign: F_p·cos φ, φ the signed angle in the
      ground plane between that force and the travel. (The paper's α and β are folded
      into [0, π/2], so cos(β − α) is never negative: it counts a push with a backward
      part as a forward one.) 0 while no skate pushes.
    * ``stationary_load`` N_s [N]: the stationary skate's normal force.

    Assumptions:

    * The pushing skate's force is measured at the floor, so it already holds that skate's
      own rolling resistance and its wheels' spin-up; the model adds neither again.
    * The stationary skate rolls: no sliding friction. It resists by rolling resistance
      on its own load, C_rr·N_s (not on the whole weight: the pushing skate carries the
      rest), taken to oppose forward motion, so the formula holds while the robot rolls
      forward (no static friction at rest, no rolling backwards); and its n wheels, rolling
      without slip at the robot's acceleration, add the effective mass n·I/r² [kg].
    * The stationary skate takes no other force along travel (it points along it), the
      skate in the air (steps 3 and 6) none, and air drag and bearing friction are
      neglected. These are what the model leaves out; docs/equation17.md measures them.
    """
    (push, load), shape = _as_float_arrays(push_along_travel, stationary_load)
    effective_mass = consts.mass_kg + consts.wheels_per_skate * consts.wheel_inertia_kgm2 / (
        consts.wheel_radius_m ** 2)
    return _shaped((push - consts.c_rr * load) / effective_mass, shape)


def rolling_y_ddot(consts: ModelConstants, theta_ddot: ArrayLike) -> ArrayOrFloat:
    """
    Compute ÿ = r·θ̈ (m/s², along ROS x), the kinematics of rolling without slip.

    ``theta_ddot`` is θ̈ of the stationary skate's wheels in rad/s² (positive
    when rolling forward); r is ``consts.wheel_radius_m``.  Assumes the wheel
    neither slips nor skids and that the skate's axle moves with the robot
    along the travel direction (the stationary skate points forward).
    """
    (theta_ddot,), shape = _as_float_arrays(theta_ddot)
    return _shaped(consts.wheel_radius_m * theta_ddot, shape)


def agreement(
    model_y_ddot: ArrayLike,
    measured_y_ddot: ArrayLike,
) -> Dict[str, Optional[float]]:
    """
    Compare a model's ÿ with the measured ÿ over a run.

    Both inputs are accelerations in m/s² of the same shape (flattened).
    Pairs in which either value is not finite are dropped.  Returns a dict
    with ``samples`` (int, pairs kept), ``rmse_mps2`` (root mean square of
    model − measured), ``bias_mps2`` (mean of model − measured) and
    ``correlation`` (Pearson's r).  ``rmse_mps2`` and ``bias_mps2`` are None
    when no pair is left; ``correlation`` is None with fewer than 3 pairs or
    when either series has zero variance.

    Raises ValueError when the inputs' shapes differ.
    """
    model = np.asarray(model_y_ddot, dtype=float)
    measured = np.asarray(measured_y_ddot, dtype=float)
    if model.shape != measured.shape:
        raise ValueError(
            f'model and measured must have the same shape, got {model.shape} and '
            f'{measured.shape}')
    model = model.ravel()
    measured = measured.ravel()
    keep = np.isfinite(model) & np.isfinite(measured)
    model = model[keep]
    measured = measured[keep]
    samples = int(model.size)

    result: Dict[str, Optional[float]] = {
        'samples': samples, 'rmse_mps2': None, 'bias_mps2': None, 'correlation': None}
    if samples == 0:
        return result
    error = model - measured
    result['rmse_mps2'] = float(np.sqrt(np.mean(error ** 2)))
    result['bias_mps2'] = float(np.mean(error))
    constant = bool(np.ptp(model) == 0.0 or np.ptp(measured) == 0.0)
    if samples >= 3 and not constant:
        dm = model - model.mean()
        dy = measured - measured.mean()
        denominator = math.sqrt(float(np.sum(dm ** 2)) * float(np.sum(dy ** 2)))
        if denominator > 0.0:
            r = float(np.sum(dm * dy)) / denominator
            result['correlation'] = max(-1.0, min(1.0, r))
    return result

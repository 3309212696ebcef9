"""kss747.kinematics.body_rates / body_accelerations: the one statement of the body rates of
yaw-pitch-roll Euler angles, used by the kinematic scenarios (analytic Euler rates) and by the
commanded cab's cues (``cues.cab``, Euler rates by central differences)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from kss747 import cues
from kss747.frame import FRAME_S
from kss747.kinematics import body_accelerations, body_rates
from kss747.platform import rotation_matrices


def _attitude(t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A smooth attitude with all three angles moving at once: (phi, theta, psi) and its
    first and second time derivatives, analytic, each (3, n)."""
    a, w = np.array([0.4, 0.3, 0.8]), np.array([0.7, 1.1, 0.5])
    euler = a[:, None] * np.sin(w[:, None] * t + 0.2)
    euler_d = (a * w)[:, None] * np.cos(w[:, None] * t + 0.2)
    euler_dd = -(a * w * w)[:, None] * np.sin(w[:, None] * t + 0.2)
    return euler, euler_d, euler_dd


def test_body_rates_are_the_angular_velocity_of_the_platforms_rotation():
    """omega x = R^T R' for R = Rz(psi) Ry(theta) Rx(phi) (``platform.rotation_matrices``, the
    platform's and the program's convention): R' by a central difference in time (h = 1e-6 s,
    error ~1e-12), against ``body_rates`` of the analytic Euler rates."""
    t, h = np.linspace(0.0, 6.0, 61), 1e-6
    euler, euler_d, _ = _attitude(t)
    r = rotation_matrices(euler[2], euler[1], euler[0])
    plus, minus = (_attitude(t + s)[0] for s in (h, -h))
    r_dot = (rotation_matrices(plus[2], plus[1], plus[0])
             - rotation_matrices(minus[2], minus[1], minus[0])) / (2 * h)
    skew = np.einsum("nji,njk->nik", r, r_dot)                 # R^T R' = [omega]x
    omega = np.stack([skew[:, 2, 1], skew[:, 0, 2], skew[:, 1, 0]])
    assert np.abs(omega).max() > 0.3                            # every axis moves
    assert np.allclose(body_rates(euler, euler_d), omega, rtol=0, atol=1e-8)


def test_body_accelerations_are_the_time_derivative_of_the_body_rates():
    t, h = np.linspace(0.0, 6.0, 61), 1e-5
    euler, euler_d, euler_dd = _attitude(t)
    plus, minus = (body_rates(*_attitude(t + s)[:2]) for s in (h, -h))
    assert np.allclose(body_accelerations(euler, euler_d, euler_dd), (plus - minus) / (2 * h),
                       rtol=0, atol=1e-8)


def test_body_rates_of_a_known_attitude():
    """A pure roll at 0.1 rad/s with theta = 0 is p = 0.1; a yaw at 0.2 rad/s with theta = 0.3
    is p = -0.2 sin 0.3, q = 0, r = 0.2 cos 0.3."""
    one = np.ones(3)
    assert np.array_equal(body_rates(np.zeros((3, 3)), np.stack([0.1 * one, 0 * one, 0 * one])),
                          [[0.1] * 3, [0.0] * 3, [0.0] * 3])
    euler = np.stack([0 * one, 0.3 * one, 0 * one])
    assert np.allclose(body_rates(euler, np.stack([0 * one, 0 * one, 0.2 * one])).T,
                       [[-0.2 * math.sin(0.3), 0, 0.2 * math.cos(0.3)]], rtol=0, atol=1e-15)


def test_the_cabs_commanded_rates_are_body_rates_of_the_differenced_attitude():
    """``cues.cab`` forms the commanded rates from the recorded attitude MYAWSM, MPITCHSM,
    MROLLSM: ``body_rates`` of it with the Euler rates by ``np.gradient`` over the 50 ms frames
    (central, one-sided at the ends), bit for bit; one frame has no rate (zero)."""
    t = np.arange(200) * FRAME_S
    euler, _, _ = _attitude(t)
    zero = np.zeros_like(t)
    si = {"MXMDD": zero, "MYMDD": zero, "MZMDD": zero,
          "MROLLSM": euler[0], "MPITCHSM": euler[1], "MYAWSM": euler[2]}
    got = cues.cab(si).rates
    want = body_rates(euler, np.gradient(euler, FRAME_S, axis=1)).T
    assert got.shape == (200, 3) and np.array_equal(got, want)
    exact = body_rates(*_attitude(t)[:2]).T
    assert np.abs(got - exact)[1:-1].max() == pytest.approx(0, abs=2e-3)   # O(T^2 w^3 a)
    assert np.array_equal(cues.cab({k: v[:1] for k, v in si.items()}).rates, np.zeros((1, 3)))

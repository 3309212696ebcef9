"""The kinematic scenarios (exact tests): each one ``kinematics.derive`` of one ``Motion``
(``KINEMATIC``, by name)."""
from __future__ import annotations

import math

import numpy as np

from kss747.kinematics import (
    Motion,
    after,
    at_frames,
    derive_frames,
    fine_times,
    integral,
    lag_integral,
)
from kss747.scenarios import History, Scenario, frame_times
from kss747.variables import G

DEG = math.pi / 180


def _still(t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    z = np.zeros((3, len(t)))
    return z, z.copy(), z.copy()


def _grids(seconds: float) -> tuple[np.ndarray, np.ndarray]:
    """The fine grid of a run of ``seconds`` (``fine_times``) and its frames (``at_frames``)."""
    t = fine_times(seconds)
    return t, at_frames(t)


def _level_flight(t, tf, speed, theta, bank=None, on_ground=False) -> Motion:
    """Level flight (or ground roll) at constant ``speed`` (m/s) and pitch ``theta``, at the
    frames ``tf`` of the fine grid ``t``; with a bank history ``bank(t)`` = (phi, phi', phi'')
    (``bank(t, False)`` = (phi,)) the heading turns at g tan(phi) / V (coordinated; psi
    integrated on the fine grid)."""
    euler, euler_d, euler_dd = _still(tf)
    euler[1] = theta
    if bank is not None:
        phi = bank(tf)
        euler[0], euler_d[0], euler_dd[0] = phi
        psi_d = G * np.tan(bank(t, False)[0]) / speed
        euler_d[2] = at_frames(psi_d)
        euler_dd[2] = G * phi[1] / (np.cos(phi[0]) ** 2 * speed)
        euler[2] = at_frames(integral(psi_d, t))
    psi_d, cos_psi, sin_psi = euler_d[2], np.cos(euler[2]), np.sin(euler[2])
    vel = np.stack([speed * cos_psi, speed * sin_psi, np.zeros_like(tf)])
    acc = np.stack([-speed * psi_d * sin_psi, speed * psi_d * cos_psi, np.zeros_like(tf)])
    return Motion(tf, euler, euler_d, euler_dd, vel, acc, np.full(len(tf), on_ground))


def _frames_between(seconds: float, start: float, stop: float) -> np.ndarray:
    t = frame_times(seconds)
    return after(t, start) & ~after(t, stop)


def rest(seconds: float) -> History:
    """On the ground, standing still: every analogue input 0 (cosines 1)."""
    tf = _grids(seconds)[1]
    euler, d, dd = _still(tf)
    z = np.zeros((3, len(tf)))
    return derive_frames(Motion(tf, euler, d, dd, z, z.copy(), np.ones(len(tf), bool)),
                         meta={"scenario": "rest"})


SURGE = {"start": 2.0, "acceleration": 2.0}


def surge_step(seconds: float) -> History:
    """On the ground, at rest until 2 s, then a sustained 2 m/s^2 forward ground acceleration
    (u' = 2, level, no rotation: MFXWB = 2/g). The speed is not an input of the program, so the
    step is held for any duration (the ground speed is non-zero from the first frame after 2 s)."""
    t, tf = _grids(seconds)
    euler, d, dd = _still(tf)
    a = SURGE["acceleration"] * after(t, SURGE["start"])
    acc = np.stack([at_frames(a), 0 * tf, 0 * tf])
    vel = np.stack([at_frames(integral(a, t)), 0 * tf, 0 * tf])
    return derive_frames(Motion(tf, euler, d, dd, vel, acc, np.ones(len(tf), bool)),
                         meta={"scenario": "surge-step", **SURGE})


def heave_step(seconds: float) -> History:
    """In the air, level at 100 m/s and 3 deg pitch; from 2 s to 7 s an upward c.g.
    acceleration of 1 m/s^2 (a 5 s step), then a steady 5 m/s climb (alpha follows)."""
    t, tf = _grids(seconds)
    m = _level_flight(t, tf, 100.0, 3 * DEG)
    up = -1.0 * (after(t, 2.0) & ~after(t, 7.0))
    acc = m.acc.copy()
    vel = m.vel.copy()
    acc[2], vel[2] = at_frames(up), at_frames(integral(up, t))
    return derive_frames(Motion(tf, m.euler, m.euler_d, m.euler_dd, vel, acc, m.on_ground),
                         meta={"scenario": "heave-step"})


AILERON = {"speed": 130.0, "theta": 2.5 * DEG, "rate": 5 * DEG, "start": 1.0, "neutral": 6.0,
           "tau": 0.3}
"""The Fig. 1 roll: an aileron step at 1 s gives a roll rate reaching 5 deg/s in about 1 s
(first order, tau 0.3 s); aileron neutral at 6 s; then a steady 25 deg coordinated turn."""


def _aileron_bank(t: np.ndarray, derivatives: bool = True) -> tuple[np.ndarray, ...]:
    """(phi, phi', phi'') of the Fig. 1 roll on the grid ``t``; (phi,) without
    ``derivatives``."""
    a = AILERON
    on = lag_integral(t, a["start"], a["tau"], derivatives)
    off = lag_integral(t, a["neutral"], a["tau"], derivatives)
    return tuple(a["rate"] * (x - y) for x, y in zip(on, off))


def _aileron_motion(t: np.ndarray, tf: np.ndarray) -> Motion:
    """The Fig. 1 motion at the frames ``tf`` of the fine grid ``t``."""
    a = AILERON
    return _level_flight(t, tf, a["speed"], a["theta"], _aileron_bank)


def aileron_step(seconds: float) -> History:
    """Report Fig. 1 as kinematics: level flight at 130 m/s, 2.5 deg pitch; an aileron step at
    1 s rolls the aircraft at a rate that becomes constant (5 deg/s) in about 1 s; aileron
    neutral at 6 s (the rate decays as it rose); the 25 deg bank is then held in a coordinated
    turn (heading rate g tan(phi) / V)."""
    return derive_frames(_aileron_motion(*_grids(seconds)),
                         meta={"scenario": "aileron-step", **AILERON})


LIFTOFF = {"speed": 60.0, "acceleration": 2.0, "rotate": 4.0, "liftoff": 7.0}


def liftoff(seconds: float) -> History:
    """Ground roll from 60 m/s at 2 m/s^2; rotation at 4 s (pitch rate 2.5 deg/s for 3 s,
    first order, tau 0.3 s); lift-off at 7 s (on-ground flag off), an upward acceleration of
    1.5 m/s^2 for 3 s (then a steady climb); the forward acceleration decays with 10 s."""
    t, tf = _grids(seconds)
    c = LIFTOFF
    euler, euler_d, euler_dd = _still(tf)
    on = lag_integral(tf, c["rotate"], 0.3)
    off = lag_integral(tf, c["liftoff"], 0.3)
    rate = 2.5 * DEG
    euler[1], euler_d[1], euler_dd[1] = (rate * (x - y) for x, y in zip(on, off))
    airborne = after(t, c["liftoff"])
    decay = np.exp(-np.clip(t - c["liftoff"], 0, None) / 10.0)
    ax = c["acceleration"] * np.where(airborne, decay, 1.0)
    az = -1.5 * (airborne & ~after(t, c["liftoff"] + 3.0))
    vel = np.stack([at_frames(integral(ax, t, c["speed"])), 0 * tf, at_frames(integral(az, t))])
    acc = np.stack([at_frames(ax), 0 * tf, at_frames(az)])
    return derive_frames(Motion(tf, euler, euler_d, euler_dd, vel, acc, ~at_frames(airborne)),
                         meta={"scenario": "liftoff", **LIFTOFF})


TOUCHDOWN = {"speed": 70.0, "sink": 2.0, "theta": 2 * DEG, "touchdown": 3.0, "arrest": 0.5,
             "brake": 2.5}


def touchdown_step(seconds: float) -> History:
    """Approach at 70 m/s, 2 deg pitch, sinking 2 m/s; touchdown at 3 s (on-ground flag on):
    the sink is arrested in 0.5 s (a 4 m/s^2 upward step), the nose is lowered from 3.5 s
    (1 deg/s for 2 s) and the brakes decelerate the roll at 2.5 m/s^2 from 4 s to standstill
    (28 s later; then the ground speed is zero)."""
    t, tf = _grids(seconds)
    c = TOUCHDOWN
    euler, euler_d, euler_dd = _still(tf)
    on = lag_integral(tf, 3.5, 0.3)
    off = lag_integral(tf, 5.5, 0.3)
    euler[1], euler_d[1], euler_dd[1] = (-1 * DEG * (x - y) for x, y in zip(on, off))
    euler[1] += c["theta"]
    t_td = c["touchdown"]
    az = -c["sink"] / c["arrest"] * (after(t, t_td) & ~after(t, t_td + c["arrest"]))
    stop = 4.0 + c["speed"] / c["brake"]
    ax = -c["brake"] * (after(t, 4.0) & ~after(t, stop))
    vel = np.stack([np.maximum(at_frames(integral(ax, t, c["speed"])), 0.0), 0 * tf,
                    np.maximum(at_frames(integral(az, t, c["sink"])), 0.0)])
    acc = np.stack([at_frames(ax), 0 * tf, at_frames(az)])
    return derive_frames(Motion(tf, euler, euler_d, euler_dd, vel, acc, after(tf, t_td)),
                         meta={"scenario": "touchdown-step", **TOUCHDOWN})


FREEZE = {"start": 3.0, "stop": 5.0}


def freeze(seconds: float) -> History:
    """The aileron-step motion with flight freeze (ACTFLG04 = 0880) from 3 s to 5 s; the
    inputs go on changing during the freeze, so that holding them is the program's doing."""
    return derive_frames(_aileron_motion(*_grids(seconds)),
                         freeze=_frames_between(seconds, FREEZE["start"], FREEZE["stop"]),
                         meta={"scenario": "freeze", **FREEZE})


RETURN = {"press": 8.0, "release": 8.5}


def return_to_ground(seconds: float) -> History:
    """The aileron-step motion until 8 s; then the instructor's return-to-ground button
    (DISOP075 bit 12 = 0) for 10 frames, and the flight program puts the aircraft on the ground
    at rest from 8 s on (every input 0, on ground, ground speed zero)."""
    t, tf = _grids(seconds)
    m = _aileron_motion(t, tf)
    flying = ~after(tf, RETURN["press"])
    keep = [np.where(flying, x, 0.0) for x in (m.euler, m.euler_d, m.euler_dd, m.vel, m.acc)]
    return derive_frames(Motion(tf, *keep, ~flying),
                         return_to_ground=_frames_between(seconds, RETURN["press"],
                                                          RETURN["release"]),
                         meta={"scenario": "return-to-ground", **RETURN})


KINEMATIC: dict[str, Scenario] = {
    s.name: s for s in (
        Scenario("rest", rest.__doc__.split("\n")[0], rest),
        Scenario("surge-step", "ground acceleration step of 2 m/s^2 at 2 s, sustained",
                 surge_step),
        Scenario("heave-step", "in the air, 1 m/s^2 upward acceleration from 2 s to 7 s",
                 heave_step),
        Scenario("aileron-step", "Fig. 1: roll rate constant (5 deg/s) in ~1 s, aileron "
                 "neutral at 6 s, 25 deg coordinated turn", aileron_step),
        Scenario("liftoff", "ground roll, rotation at 4 s, lift-off at 7 s, climb", liftoff),
        Scenario("touchdown-step", "touchdown at 3 s (sink arrested in 0.5 s), braking",
                 touchdown_step),
        Scenario("freeze", "aileron-step with flight freeze from 3 s to 5 s", freeze),
        Scenario("return-to-ground", "aileron-step, return-to-ground button at 8 s for "
                 "10 frames, aircraft at rest on the ground", return_to_ground),
    )}
"""The kinematic scenarios by name (each one ``derive`` of one ``Motion``)."""

"""Camber lines (flat, NACA 4-digit, coordinate file) and the prescribed motions."""

import math

import numpy as np
import pytest

from ldvm_cosim import AeroSolver, BodyState, SolverConfig
from ldvm_cosim.aero.camber import CoordinateCamber, Naca4, camber_from_spec
from ldvm_cosim.motion import Eldredge, Harmonic, Tabulated, anderson, motion_from_dict


def naca4_coordinates(m, p, t, n=81):
    """Selig-format coordinates of a NACA 4-digit-like section with the thickness added vertically,
    so that the exact mid-surface is the NACA mean line."""
    beta = np.linspace(0, np.pi, n)
    x = 0.5 * (1 - np.cos(beta))
    yt = 5 * t * (0.2969 * np.sqrt(x) - 0.1260 * x - 0.3516 * x**2 + 0.2843 * x**3 - 0.1036 * x**4)
    c = Naca4(m, p)
    yc = c.eta(x)
    xu, yu = x, yc + yt
    xl, yl = x, yc - yt
    return np.concatenate([xu[::-1], xl[1:]]), np.concatenate([yu[::-1], yl[1:]])


def test_naca_codes():
    c = camber_from_spec("NACA2412")
    assert isinstance(c, Naca4) and c.m == 0.02 and c.p == 0.4
    assert camber_from_spec("0012").is_flat
    assert abs(c.eta(np.array([0.4]))[0] - 0.02) < 1e-15
    assert abs(c.slope(np.array([0.4]))[0]) < 1e-15


def test_coordinate_file_camber_matches_the_mean_line(tmp_path):
    x, y = naca4_coordinates(0.04, 0.4, 0.12, n=161)
    path = tmp_path / "naca4412.dat"
    path.write_text("NACA 4412\n" + "\n".join(f"{a:.8f} {b:.8f}" for a, b in zip(x, y)))
    c = CoordinateCamber(path)
    xs = np.linspace(0.05, 0.95, 19)
    assert np.max(np.abs(c.eta(xs) - Naca4(0.04, 0.4).eta(xs))) < 1e-4
    s = AeroSolver(SolverConfig(foil=str(path)))
    a_file = s.quasi_steady(BodyState())
    a_naca = AeroSolver(SolverConfig(foil="NACA4412")).quasi_steady(BodyState())
    assert abs(a_file[0] - a_naca[0]) < 2e-3 and abs(a_file[1] - a_naca[1]) < 2e-3


def test_missing_coordinate_file_is_a_clear_error():
    with pytest.raises(FileNotFoundError, match="foil"):
        SolverConfig(foil="/no/such/file.dat") and AeroSolver(SolverConfig(foil="/no/such/file.dat"))


def test_cambered_zero_lift_angle():
    """NACA 2412 thin-aerofoil zero-lift angle: −2.08° (Abbott & von Doenhoff, thin theory)."""
    s = AeroSolver(SolverConfig(foil="NACA2412"))
    a = s.quasi_steady(BodyState())
    alpha_l0 = -(a[0] + a[1] / 2)  # Cl = 2π(α + A0' + A1/2) for small α
    assert math.degrees(alpha_l0) == pytest.approx(-2.077, abs=0.01)


def test_harmonic_rates_are_derivatives():
    m = Harmonic.from_k(0.7, alpha_mean=0.1, alpha_amp=0.2, alpha_phase=0.4, h_amp=0.3, beta_amp=0.05, beta_phase=1)
    t, e = 1.3, 1e-6
    s0, s1, s = m(t - e), m(t + e), m(t)
    for f in ("alpha", "h", "beta"):
        assert (getattr(s1, f) - getattr(s0, f)) / (2 * e) == pytest.approx(getattr(s, f + "_dot"), rel=1e-7, abs=1e-9)
    assert m.reduced_frequency() == pytest.approx(0.7)


def test_eldredge_ramp_hold_return():
    m = Eldredge(amplitude=math.radians(25), t1=1, t2=3, t3=4, t4=6, a=11)
    assert abs(m(0.0).alpha) < 1e-8 and abs(m(8.0).alpha) < 1e-8
    assert m(3.5).alpha == pytest.approx(math.radians(25), rel=1e-3)
    e = 1e-6
    assert (m(2 + e).alpha - m(2 - e).alpha) / (2 * e) == pytest.approx(m(2).alpha_dot, rel=1e-6)


def test_tabulated_from_csv(tmp_path):
    t = np.linspace(0, 2, 201)
    path = tmp_path / "m.csv"
    path.write_text("t,alpha_deg,h\n" + "\n".join(f"{a},{math.degrees(0.1 * math.sin(a))},{0.2 * a}" for a in t))
    m = Tabulated.from_csv(path)
    s = m(1.0)
    assert s.alpha == pytest.approx(0.1 * math.sin(1.0), abs=1e-8)
    assert s.alpha_dot == pytest.approx(0.1 * math.cos(1.0), abs=1e-5)
    assert s.h_dot == pytest.approx(0.2, abs=1e-9)
    with pytest.raises(ValueError, match="'t'"):
        bad = tmp_path / "bad.csv"
        bad.write_text("x,alpha\n0,1\n1,2\n")
        Tabulated.from_csv(bad)


def test_anderson_readings():
    st = 0.3
    k1 = anderson(0.75, math.radians(15), math.radians(90), st, reading="max_aoa", strouhal_basis="heave")
    assert k1.theta0 == pytest.approx(math.atan(math.pi * st) - math.radians(15))
    k2 = anderson(0.75, math.radians(15), math.radians(90), st, reading="pitch_amplitude", strouhal_basis="heave")
    assert k2.theta0 == pytest.approx(math.radians(15))
    # St = 2 f h0 / U
    assert 2 * (k1.omega / (2 * math.pi)) * 0.75 == pytest.approx(st)
    # the maximum of the harmonic angle of attack θ(t) − arctan(πSt) cos ωt is α0 (ψ = 75° too)
    k3 = anderson(0.75, math.radians(15), math.radians(75), 0.355, strouhal_basis="heave")
    m = k3.motion()
    t = np.linspace(0, 2 * math.pi / k3.omega, 4001)
    a = math.atan(math.pi * 0.355)
    aoa = np.array([m(x).alpha for x in t]) - a * np.cos(k3.omega * t)
    assert np.max(np.abs(aoa)) == pytest.approx(math.radians(15), rel=1e-4)
    # the heave is h0 sin ωt and the pitch θ0 sin(ωt + ψ)
    s = m(0.37)
    assert s.h == pytest.approx(0.75 * math.sin(k3.omega * 0.37))
    assert s.alpha == pytest.approx(k3.theta0 * math.sin(k3.omega * 0.37 + math.radians(75)))


def test_motion_from_case_table():
    m = motion_from_dict({"kind": "harmonic", "k": 0.5, "alpha_amp_deg": 2.0, "h_amp": 0.1})
    assert isinstance(m, Harmonic) and m.alpha_amp == pytest.approx(math.radians(2))
    with pytest.raises(ValueError, match="unknown keys"):
        motion_from_dict({"kind": "harmonic", "k": 0.5, "alpah_amp": 1.0})
    with pytest.raises(ValueError, match="kind"):
        motion_from_dict({"kind": "wobble"})

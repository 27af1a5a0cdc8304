"""Theodorsen's theory with a flap: published anchors, limits, kinematic identities, and an independent
frequency-domain vortex-lattice reference written here in the project's conventions (docs/formulation.md)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad
from scipy.special import exp1

from ldvm_cosim.theory.garrick import harmonic_lesp
from ldvm_cosim.theory.theodorsen import (
    aero_matrix,
    harmonic_loads,
    steady_thin_aerofoil,
    t_functions,
    theodorsen_function,
    theodorsen_operators,
)

# --------------------------------------------------------------------------------------------------
# An independent reference: harmonic vortex lattice on the chord, continuous harmonic wake
# --------------------------------------------------------------------------------------------------


def _vlm(k, alpha=0.0, h=0.0, beta=0.0, pivot=0.25, hinge=0.75, n=240):
    """Flat plate (c = U = ρ = 1) in harmonic motion, project conventions; returns
    (cl, cm about the pivot, ch, panel circulations, panel edges).

    Lumped vortices at the panel quarter points, collocation at the three-quarter points; panels
    cosine-spaced separately ahead of and aft of the hinge (the hinge is a panel edge). Boundary
    condition: induced normal velocity = ḣ − α̇(x − x_p) − Uα − H(x − x_b)(β̇(x − x_b) + Uβ). The wake
    (x > 1) carries γ_w = −(iω/U) Γ_b e^{−iω(x−1)/U} (Kelvin), its downwash integrated with E1.
    Pressure jump ρ(Uγ + iω∫₀ˣγ), the running circulation taken at the panel middle.
    """
    omega = 2.0 * k
    th_h = math.acos(1.0 - 2.0 * hinge)
    n1 = max(2, int(round(n * th_h / math.pi)))
    th = np.concatenate([np.linspace(0, th_h, n1 + 1), np.linspace(th_h, math.pi, n - n1 + 1)[1:]])
    edges = 0.5 * (1.0 - np.cos(th))
    dx = np.diff(edges)
    xv = edges[:-1] + 0.25 * dx
    xc = edges[:-1] + 0.75 * dx
    xm = edges[:-1] + 0.5 * dx
    infl = -1.0 / (2.0 * math.pi * (xc[:, None] - xv[None, :]))  # clockwise Γ positive
    if k > 0:
        d = 1.0 - xc
        infl = infl + ((-1j * omega) / (2 * math.pi) * np.exp(1j * omega * d) * exp1(1j * omega * d))[:, None]
    aft = xc > hinge
    w = 1j * omega * h - 1j * omega * alpha * (xc - pivot) - alpha - aft * (1j * omega * beta * (xc - hinge) + beta)
    gam = np.linalg.solve(infl, w.astype(complex))
    phi = np.cumsum(gam) - 0.5 * gam
    steady, unsteady = gam, 1j * omega * phi * dx
    cl = (steady + unsteady).sum() / 0.5
    cm = (-steady * (xv - pivot) - unsteady * (xm - pivot)).sum() / 0.5
    flap = xm > hinge
    ch = ((steady * (hinge - xv) + unsteady * (hinge - xm)) * flap).sum() / 0.5
    return cl, cm, ch, gam, edges


def _vlm_extrapolated(**kw):
    """First-order Richardson extrapolation of the lattice loads from n = 240 and n = 480."""
    a = np.array(_vlm(n=240, **kw)[:3])
    b = np.array(_vlm(n=480, **kw)[:3])
    return 2.0 * b - a


# --------------------------------------------------------------------------------------------------
# Theodorsen's function
# --------------------------------------------------------------------------------------------------


def test_theodorsen_function_anchor():
    c = theodorsen_function(0.1)
    assert abs(c - (0.83192 - 0.17230j)) < 1e-5


def test_theodorsen_function_limits_and_symmetry():
    assert theodorsen_function(0.0) == 1.0
    assert abs(theodorsen_function(1e-8) - 1.0) < 1e-6
    assert abs(theodorsen_function(2000.0) - 0.5) < 1e-3
    k = np.array([0.05, 0.3, 1.0, 4.0])
    c = theodorsen_function(k)
    assert c.shape == (4,)
    assert np.allclose(theodorsen_function(-k), np.conj(c))
    # |C - 1/2| <= 1/2 (F² + G² <= F): the wake only ever takes energy
    assert np.all(np.abs(c - 0.5) <= 0.5)
    assert np.all(c.imag < 0)


# --------------------------------------------------------------------------------------------------
# Published anchors
# --------------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "k, cl",
    [(0.1, 5.3197 - 0.2457j), (0.5, 3.8377 + 2.5023j), (1.0, 2.4486 + 5.9009j)],
)
def test_pitch_about_quarter_chord_lift_anchor(k, cl):
    loads = harmonic_loads(k, alpha0=1.0, pivot=0.25)
    assert abs(loads.cl - cl) < 1e-4


def test_pitch_about_quarter_chord_moment_anchor():
    loads = harmonic_loads(0.5, alpha0=1.0, pivot=0.25)
    assert abs(loads.cm - (0.1473 - 0.7854j)) < 1e-4
    # about the quarter chord the circulatory moment vanishes: the lagged lift acts there
    assert abs(loads.cm_circulatory) < 1e-12


def test_flap_only_lift_anchor():
    loads = harmonic_loads(3.93, beta0=math.radians(5.0), hinge=0.75)
    assert abs(loads.cl - (0.01233 + 0.42473j)) < 1e-5


def test_steady_flap_lift_slope_and_a0():
    steady = steady_thin_aerofoil(alpha=0.0, beta=1.0, hinge=0.75)
    assert abs(steady.cl - 3.8264) < 1e-4
    assert abs(steady.a0 - 1.0 / 3.0) < 1e-12  # A0 = α + β/3 at hinge 0.75
    low_k = harmonic_loads(1e-7, beta0=1.0, hinge=0.75)
    assert abs(low_k.cl - 3.8264) < 1e-4


def test_steady_a0_general_hinge():
    for hinge in (0.6, 0.7, 0.8, 0.9):
        th = math.acos(1 - 2 * hinge)
        s = steady_thin_aerofoil(alpha=0.1, beta=0.2, hinge=hinge)
        assert s.a0 == pytest.approx(0.1 + 0.2 * (1 - th / math.pi), abs=1e-14)


# --------------------------------------------------------------------------------------------------
# Steady limit against an independent integration of the steady pressure
# --------------------------------------------------------------------------------------------------


def _steady_by_quadrature(alpha, beta, pivot, hinge):
    """Integrate Δp = ρUγ of the closed-form steady sheet of a flapped plate (c = U = ρ = 1).

    γ/(2U) = A0 cot(θ/2) + (β/π) ln|sin((θ + θh)/2) / sin((θ − θh)/2)| (the sum of the Glauert series
    A_n = 2β sin(nθh)/(nπ)), with x = (1 − cos θ)/2, dx = sin θ/2 dθ.
    """
    th_h = math.acos(1 - 2 * hinge)
    a0 = alpha + beta * (1 - th_h / math.pi)

    def gamma_dx(t):
        g = 2 * a0 * (1 + math.cos(t)) / math.sin(t) * 0.5 * math.sin(t)
        g += 2 * (beta / math.pi) * math.log(abs(math.sin((t + th_h) / 2) / math.sin((t - th_h) / 2))) * 0.5 * math.sin(t)
        return g

    def x(t):
        return 0.5 * (1 - math.cos(t))

    opts = dict(points=[th_h], limit=200)
    cl = quad(gamma_dx, 0, math.pi, **opts)[0] / 0.5
    cm = quad(lambda t: gamma_dx(t) * (pivot - x(t)), 0, math.pi, **opts)[0] / 0.5
    ch = quad(lambda t: gamma_dx(t) * (hinge - x(t)), th_h, math.pi, limit=200)[0] / 0.5
    return cl, cm, ch


@pytest.mark.parametrize("pivot, hinge", [(0.25, 0.75), (0.4, 0.6), (0.1, 0.85), (0.5, 0.7)])
def test_steady_thin_aerofoil_against_pressure_integral(pivot, hinge):
    alpha, beta = 0.07, 0.11
    cl, cm, ch = _steady_by_quadrature(alpha, beta, pivot, hinge)
    s = steady_thin_aerofoil(alpha, beta, pivot, hinge)
    assert s.cl == pytest.approx(cl, abs=1e-8)
    assert s.cm == pytest.approx(cm, abs=1e-8)
    assert s.ch == pytest.approx(ch, abs=1e-8)


@pytest.mark.parametrize("pivot, hinge", [(0.25, 0.75), (0.3, 0.6), (0.45, 0.9)])
def test_zero_frequency_limit_is_steady_theory(pivot, hinge):
    alpha, beta = 0.05, -0.08
    s = steady_thin_aerofoil(alpha, beta, pivot, hinge)
    h = harmonic_loads(1e-9, alpha0=alpha, beta0=beta, pivot=pivot, hinge=hinge)
    assert h.cl == pytest.approx(s.cl, abs=1e-6)
    assert h.cm == pytest.approx(s.cm, abs=1e-6)
    assert h.ch == pytest.approx(s.ch, abs=1e-6)
    assert abs(harmonic_lesp(1e-9, alpha0=alpha, beta0=beta, pivot=pivot, hinge=hinge) - s.a0) < 1e-6


# --------------------------------------------------------------------------------------------------
# Independent vortex-lattice reference: every DOF, every load, several geometries
# --------------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "kw",
    [
        dict(k=0.5, alpha=1.0, pivot=0.25),
        dict(k=0.3, beta=1.0, pivot=0.4, hinge=0.6),
        dict(k=1.2, h=1.0, pivot=0.3, hinge=0.8),
        dict(k=0.7, alpha=1.0, pivot=0.35, hinge=0.7),
        dict(k=2.0, beta=1.0, pivot=0.1, hinge=0.9),
        dict(k=3.93, beta=1.0, pivot=0.25, hinge=0.75),
    ],
)
def test_against_vortex_lattice(kw):
    ref = _vlm_extrapolated(**kw)
    loads = harmonic_loads(
        kw["k"],
        alpha0=kw.get("alpha", 0.0),
        h0=kw.get("h", 0.0),
        beta0=kw.get("beta", 0.0),
        pivot=kw["pivot"],
        hinge=kw.get("hinge", 0.75),
    )
    scale = max(1.0, abs(ref[0]))
    assert abs(loads.cl - ref[0]) < 1e-3 * scale
    assert abs(loads.cm - ref[1]) < 1e-3 * scale
    assert abs(loads.ch - ref[2]) < 1e-3 * scale


def _vlm_lesp(**kw):
    """LESP from the lattice: the circulation of the first panels over ∫(1 + cos θ)dθ, calibrated by
    the same estimate at k = 0, α = 1 (whose exact A0 is 1) to remove the lattice's leading-edge bias."""

    def raw(**kk):
        gam, edges = _vlm(n=400, **kk)[3:]
        m = 8
        t = math.acos(1 - 2 * edges[m])
        return gam[:m].sum() / (t + math.sin(t))

    calib = raw(k=0.0, alpha=1.0, hinge=kw.get("hinge", 0.75))
    return raw(**kw) / calib


@pytest.mark.parametrize(
    "kw",
    [
        dict(k=0.5, alpha=1.0, pivot=0.25),
        dict(k=0.4, alpha=1.0, pivot=0.0),
        dict(k=0.4, alpha=1.0, pivot=0.8),
        dict(k=0.8, h=1.0),
        dict(k=0.6, beta=1.0, hinge=0.7, pivot=0.3),
    ],
)
def test_lesp_against_vortex_lattice(kw):
    ref = _vlm_lesp(**kw)
    lesp = harmonic_lesp(
        kw["k"],
        alpha0=kw.get("alpha", 0.0),
        h0=kw.get("h", 0.0),
        beta0=kw.get("beta", 0.0),
        pivot=kw.get("pivot", 0.25),
        hinge=kw.get("hinge"),
    )
    assert abs(lesp - ref) < 0.015 * max(1.0, abs(ref))


def test_plunge_lesp_is_lagged_plunge_velocity():
    k, h0 = 0.6, 0.3
    assert abs(harmonic_lesp(k, h0=h0) - (-theodorsen_function(k) * 2j * k * h0)) < 1e-14


# --------------------------------------------------------------------------------------------------
# Kinematic identities and structure of the operators
# --------------------------------------------------------------------------------------------------


@settings(max_examples=40, deadline=None)
@given(
    k=st.floats(0.01, 5.0),
    xp=st.floats(0.0, 1.0),
    xq=st.floats(0.0, 1.0),
    hinge=st.floats(0.55, 0.95),
)
def test_change_of_pivot_is_pitch_plus_heave(k, xp, xq, hinge):
    """Pitch α about x_p is pitch α about x_q plus a heave (up) of x_q of −α(x_q − x_p)."""
    a = harmonic_loads(k, alpha0=1.0, pivot=xp, hinge=hinge, moment_about=0.5)
    b = harmonic_loads(k, alpha0=1.0, h0=-(xq - xp), pivot=xq, hinge=hinge, moment_about=0.5)
    assert abs(a.cl - b.cl) < 1e-9 * max(1, abs(a.cl))
    assert abs(a.cm - b.cm) < 1e-9 * max(1, abs(a.cm))
    assert abs(a.ch - b.ch) < 1e-9 * max(1, abs(a.ch))


def test_plunge_is_pitch_equivalent_in_the_circulatory_part():
    """Pivot at 3/4 chord: Theodorsen's Q is α − ḣ/U, so plunge ĥ and pitch α̂ = −2ikĥ have equal
    circulatory loads (the non-circulatory ones differ)."""
    k, h0 = 0.45, 0.2
    plunge = harmonic_loads(k, h0=h0, pivot=0.75, hinge=0.8)
    pitch = harmonic_loads(k, alpha0=abs(-2j * k * h0), phase_alpha=np.angle(-2j * k * h0), pivot=0.75, hinge=0.8)
    for name in ("cl_circulatory", "cm_circulatory", "ch_circulatory"):
        assert abs(getattr(plunge, name) - getattr(pitch, name)) < 1e-12
    assert abs(plunge.cl_noncirculatory - pitch.cl_noncirculatory) > 0.01


def test_plunge_lift_closed_form():
    """Pure plunge (up): Cl = 2πk²ĥ − 4πikC(k)ĥ (apparent mass and lagged quasi-steady lift)."""
    k, h0 = 0.8, 0.1
    loads = harmonic_loads(k, h0=h0)
    assert abs(loads.cl - (2 * math.pi * k**2 * h0 - 4j * math.pi * k * theodorsen_function(k) * h0)) < 1e-12
    assert loads.ch is None


def test_parts_add_up_and_moment_transfer():
    k = 0.9
    loads = harmonic_loads(k, alpha0=0.1, h0=0.05, beta0=0.03, phase_h=1.0, phase_beta=-0.5, pivot=0.3, hinge=0.7)
    assert abs(loads.cl - loads.cl_circulatory - loads.cl_noncirculatory) < 1e-14
    assert abs(loads.cm - loads.cm_circulatory - loads.cm_noncirculatory) < 1e-14
    assert abs(loads.ch - loads.ch_circulatory - loads.ch_noncirculatory) < 1e-14
    le = harmonic_loads(k, alpha0=0.1, h0=0.05, beta0=0.03, phase_h=1.0, phase_beta=-0.5, pivot=0.3, hinge=0.7, moment_about=0.0)
    assert abs(le.cm - (loads.cm_pivot + loads.cl * (0.0 - 0.3))) < 1e-14
    assert abs(le.cm_pivot - loads.cm_pivot) < 1e-14
    # superposition
    parts = [
        harmonic_loads(k, alpha0=0.1, pivot=0.3, hinge=0.7),
        harmonic_loads(k, h0=0.05, phase_h=1.0, pivot=0.3, hinge=0.7),
        harmonic_loads(k, beta0=0.03, phase_beta=-0.5, pivot=0.3, hinge=0.7),
    ]
    assert abs(sum(p.cl for p in parts) - loads.cl) < 1e-14
    assert abs(sum(p.ch for p in parts) - loads.ch) < 1e-14


def test_apparent_mass_is_symmetric_positive_definite():
    for a, c in [(-0.5, None), (-0.4, 0.6), (0.2, 0.5), (-0.8, 0.9)]:
        ops = theodorsen_operators(a, c)
        assert np.allclose(ops.mass, ops.mass.T, atol=1e-14)
        assert np.all(np.linalg.eigvalsh(ops.mass) > 0)


def test_aero_matrix_splits_and_flap_of_zero_chord():
    ops = theodorsen_operators(-0.3, 0.4)
    total, nc, circ = aero_matrix(0.7, ops)
    assert np.allclose(total, nc + circ)
    # a flap of zero chord (hinge at the trailing edge) carries nothing
    t = t_functions(1.0, -0.3)
    for name in ("T1", "T3", "T4", "T5", "T7", "T8", "T10", "T11", "T12"):
        assert abs(getattr(t, name)) < 1e-12, name


def test_bad_input_is_refused():
    with pytest.raises(ValueError):
        harmonic_loads(0.5, beta0=0.1)  # flap motion without a hinge
    with pytest.raises(ValueError):
        harmonic_loads(-0.5, alpha0=0.1)
    with pytest.raises(ValueError):
        harmonic_loads(float("nan"), alpha0=0.1)
    with pytest.raises(ValueError):
        t_functions(1.5, 0.0)

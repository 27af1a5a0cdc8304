"""Indicial functions of thin-aerofoil theory: Wagner (step in angle of attack), Küssner (sharp gust).

s = 2Ut/c = Ut/b is the distance travelled in semichords since the step (the gust front reaching the
leading edge, for Küssner). Both functions are 0 for s < 0.

* Wagner φ(s): circulatory lift after a step change of the three-quarter-chord downwash, over its
  steady value; φ(0) = 1/2, φ(∞) = 1. Its frequency response is Theodorsen's C(k).
* Küssner ψ(s): lift after the entry of a sharp-edged vertical gust, over its steady value;
  ψ(0) = 0, ψ(∞) = 1. Its frequency response, with the gust referred to the leading edge, is
  S(k)·e^{−ik}, S the Sears function S(k) = [J0(k) − iJ1(k)]C(k) + iJ1(k) (gust at mid-chord).

"Exact" values invert the frequency response numerically. A causal step response x(s) with transfer
function H(k) obeys x(s) = (2/π) ∫₀^∞ Re H(k) sin(ks)/k dk for s > 0. To make the integral easy, the
inverse of an exponential approximation H_a (known in closed form) is subtracted:

    x(s) = x_a(s) + (2/π) ∫₀^∞ Re[H(k) − H_a(k)] sin(ks)/k dk,

with H_a Jones' approximation for Wagner and Sears' for Küssner; the remaining integrand is finite at
k = 0 and decays at k → ∞. For Wagner it decays like k⁻³ and is integrated on fixed Gauss–Legendre
panels, all s at once; for Küssner it decays only like k^{−3/2} and QUADPACK's Fourier integrals
(scipy.integrate.quad with a sine weight) are used, one s at a time.

Approximations (sums of exponentials, each the step response of a first-order lag):

* R. T. Jones (1938): φ ≈ 1 − 0.165 e^{−0.0455 s} − 0.335 e^{−0.3 s}
* W. R. Sears (Sears & Sparks 1941, as usually quoted): ψ ≈ 1 − 0.5 e^{−0.13 s} − 0.5 e^{−s}

References
----------
R. T. Jones, "Operational treatment of the nonuniform-lift theory in airplane dynamics",
NACA Report 667 (1938).

W. R. Sears and B. O. Sparks, "On the reaction of an elastic wing to vertical gusts",
Journal of the Aeronautical Sciences 9 (1941).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import quad
from scipy.special import j0, j1

from .theodorsen import theodorsen_function

__all__ = [
    "WAGNER_JONES",
    "KUSSNER_SEARS",
    "wagner",
    "kussner",
    "exponential_indicial",
    "exponential_lift_deficiency",
    "sears_function",
]

#: Jones' two-lag approximation of Wagner's function: ((A1, b1), (A2, b2)), φ ≈ 1 − Σ A_i e^{−b_i s}.
WAGNER_JONES = ((0.165, 0.0455), (0.335, 0.3))

#: Sears' two-lag approximation of Küssner's function: ψ ≈ 1 − Σ A_i e^{−b_i s}.
KUSSNER_SEARS = ((0.5, 0.13), (0.5, 1.0))

# Split of the inversion integral: QUADPACK's QAWO on [0, _K_SPLIT], QAWF on [_K_SPLIT, ∞).
_K_SPLIT = 2.0


def exponential_indicial(s, terms):
    """1 − Σ A_i exp(−b_i s) for s ≥ 0 and 0 for s < 0.

    Parameters
    ----------
    s : float or array_like
        Semichords travelled, s = 2Ut/c.
    terms : sequence of (float, float)
        ((A1, b1), (A2, b2), …).

    Returns
    -------
    ndarray
        The step response, the shape of ``s`` (0-d for a scalar).
    """
    s = np.asarray(s, dtype=float)
    out = np.ones_like(s)
    for amp, rate in terms:
        out = out - amp * np.exp(-rate * np.maximum(s, 0.0))
    return np.where(s < 0.0, 0.0, out)


def exponential_lift_deficiency(k, terms=WAGNER_JONES):
    """Frequency response of 1 − Σ A_i e^{−b_i s}: 1 − Σ A_i ik/(ik + b_i) (k = ωb/U).

    Parameters
    ----------
    k : float or array_like
        Reduced frequency k = ωb/U.
    terms : sequence of (float, float), optional
        ((A1, b1), (A2, b2), …); default :data:`WAGNER_JONES`, with which this is Jones'
        approximation of Theodorsen's C(k).

    Returns
    -------
    complex or ndarray of complex
    """
    ik = 1j * np.asarray(k, dtype=float)
    out = np.ones_like(ik)
    for amp, rate in terms:
        out = out - amp * ik / (ik + rate)
    return out if out.ndim else complex(out)


def sears_function(k):
    """Sears' function S(k) = [J0(k) − iJ1(k)] C(k) + i J1(k), gust referred to the mid-chord.

    Parameters
    ----------
    k : float or array_like
        Reduced frequency k = ωb/U.

    Returns
    -------
    complex or ndarray of complex
    """
    k = np.asarray(k, dtype=float)
    out = (j0(k) - 1j * j1(k)) * theodorsen_function(k) + 1j * j1(k)
    return out if np.ndim(out) else complex(out)


def _invert(s, response, terms):
    """x(s) = x_a(s) + (2/π)∫ Re[H − H_a] sin(ks)/k dk (module docstring), s a float.

    QUADPACK's sine-weighted integrals: QAWO on [0, ``_K_SPLIT``], QAWF on [``_K_SPLIT``, ∞).
    """
    if s < 0.0:
        return 0.0
    base = float(exponential_indicial(s, terms))
    if s == 0.0:
        return base  # the correction integral vanishes at s = 0

    def f(k):
        if k == 0.0:
            k = 1e-12
        return (response(k) - exponential_lift_deficiency(k, terms)).real / k

    head, _ = quad(f, 0.0, _K_SPLIT, weight="sin", wvar=s, limit=200)
    tail, _ = quad(f, _K_SPLIT, np.inf, weight="sin", wvar=s, limlst=100)
    return base + 2.0 / math.pi * (head + tail)


def _wagner_exact(s: np.ndarray) -> np.ndarray:
    """Exact Wagner function at many s at once: the inversion integral by Gauss–Legendre panels.

    The correction integrand g(k) = (F − F_Jones)/k is smooth, finite at k = 0 (−π/2) and decays
    like k⁻³, so the integral is truncated at k = 60 (error < 1e-6) and split into panels graded
    towards k = 0 and no wider than two periods of sin(k s_max).
    """
    s = np.asarray(s, dtype=float)
    out = np.asarray(exponential_indicial(s, WAGNER_JONES), dtype=float).copy()
    pos = s > 0.0
    if not np.any(pos):
        return out
    sp = s[pos]
    width = min(0.1, 4.0 * math.pi / float(sp.max()))
    edges = np.concatenate(([0.0], np.geomspace(1e-7, 0.05, 14), np.arange(0.05 + width, 60.0, width), [60.0]))
    edges = np.unique(edges)
    x, w = np.polynomial.legendre.leggauss(16)
    half = 0.5 * np.diff(edges)
    mid = 0.5 * (edges[1:] + edges[:-1])
    k = (mid[:, None] + half[:, None] * x[None, :]).ravel()
    wk = (half[:, None] * w[None, :]).ravel()
    g = (theodorsen_function(k) - exponential_lift_deficiency(k, WAGNER_JONES)).real / k * wk
    corr = np.empty_like(sp)
    for start in range(0, sp.size, 256):  # blocks keep the k × s matrix small
        block = sp[start : start + 256]
        corr[start : start + 256] = np.sin(np.outer(block, k)) @ g
    out[pos] = out[pos] + 2.0 / math.pi * corr
    return out


def _vectorise(fun, s):
    """``fun`` at each element of ``s`` (finite, else ``ValueError``); a float for a scalar."""
    arr = np.asarray(s, dtype=float)
    if not np.all(np.isfinite(arr)):
        raise ValueError("s must be finite")
    out = np.array([fun(float(v)) for v in arr.ravel()]).reshape(arr.shape)
    return float(out) if out.ndim == 0 else out


def wagner(s, method: str = "exact"):
    """Wagner's function φ(s), s = 2Ut/c (semichords travelled); scalar or array.

    Parameters
    ----------
    s : float or array_like
        Semichords travelled since the step, s = 2Ut/c; must be finite. φ = 0 for s < 0.
    method : {"exact", "jones"}, optional
        ``"exact"`` (default) inverts C(k) numerically (accurate to about 1e-6, vectorised over
        thousands of points at once); ``"jones"`` is Jones' approximation
        1 − 0.165e^{−0.0455 s} − 0.335e^{−0.3 s} (within about 1% of the exact function).

    Returns
    -------
    float or ndarray
        φ(s): the circulatory lift after a step change of the three-quarter-chord downwash, over its
        steady value.

    Raises
    ------
    ValueError
        For another ``method`` or a non-finite ``s``.
    """
    if method == "jones":
        out = exponential_indicial(s, WAGNER_JONES)
        return float(out) if np.ndim(out) == 0 else out
    if method != "exact":
        raise ValueError(f"method = {method!r}: use 'exact' or 'jones'")
    arr = np.asarray(s, dtype=float)
    if not np.all(np.isfinite(arr)):
        raise ValueError("s must be finite")
    out = _wagner_exact(arr)
    return float(out) if out.ndim == 0 else out


def _gust_response_le(k):
    """Lift response to a sinusoidal gust referred to the leading edge: S(k) e^{−ik}."""
    return sears_function(k) * np.exp(-1j * k)


def kussner(s, method: str = "exact"):
    """Küssner's function ψ(s), s = 2Ut/c since the gust front reached the leading edge.

    Parameters
    ----------
    s : float or array_like
        Semichords travelled since the gust front reached the leading edge; must be finite.
        ψ = 0 for s < 0.
    method : {"exact", "sears"}, optional
        ``"exact"`` (default) inverts the Sears function numerically; ``"sears"`` is Sears'
        approximation 1 − 0.5e^{−0.13 s} − 0.5e^{−s}.

    Returns
    -------
    float or ndarray
        ψ(s): the lift after the entry of a sharp-edged vertical gust, over its steady value.

    Raises
    ------
    ValueError
        For another ``method`` or a non-finite ``s``.
    """
    if method == "sears":
        out = exponential_indicial(s, KUSSNER_SEARS)
        return float(out) if np.ndim(out) == 0 else out
    if method != "exact":
        raise ValueError(f"method = {method!r}: use 'exact' or 'sears'")
    return _vectorise(lambda v: _invert(v, _gust_response_le, KUSSNER_SEARS), s)

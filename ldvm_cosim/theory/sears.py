"""Sears' function: the lift of a flat plate in a sinusoidal vertical gust (linear thin-aerofoil theory).

A frozen gust w(x, t) = w0 exp(iω(t − x/U)) (positive up, convected with the freestream U) meets a
flat plate of chord c = 2b at zero incidence. With k = ωb/U the reduced frequency and the gust
referred to the **mid-chord** (w0 is the gust's value at the mid-chord at t = 0), the lift per unit
span, positive up, is

    L = 2π ρ U b w0 S(k) e^{iωt},     S(k) = [J0(k) − i J1(k)] C(k) + i J1(k),

with C(k) Theodorsen's function (:func:`~ldvm_cosim.theory.theodorsen.theodorsen_function`) and J0,
J1 Bessel functions of the first kind (``scipy.special``); time dependence e^{iωt}. So
C_l = 2π (w0/U) S(k). The solver's gust input is the value at the **leading edge**, which the
mid-chord sees b/U later: referred to the leading edge the response is S(k) e^{−ik}
(:func:`sears_le`). S(0) = 1; |S| falls like 1/√(2πk) at large k.

:func:`sears` is :func:`ldvm_cosim.theory.wagner.sears_function` (Küssner's inversion uses it too);
this module adds the leading-edge reference and the lift coefficient used by the gust validation.

References
----------
W. R. Sears, "Some aspects of non-stationary airfoil theory and its practical application",
J. Aeronaut. Sci. 8 (1941) 104–108.
"""

from __future__ import annotations

import numpy as np

from .wagner import sears_function

__all__ = ["sears", "sears_le", "gust_lift_coefficient"]


def sears(k):
    """S(k) = [J0(k) − iJ1(k)] C(k) + iJ1(k), gust referred to the mid-chord (k = ωc/2U ≥ 0).

    Parameters
    ----------
    k : float or array_like
        Reduced frequency ωb/U.

    Returns
    -------
    complex or ndarray
        Sears' function.
    """
    return sears_function(k)


def sears_le(k):
    """Sears' function with the gust referred to the leading edge: S(k) e^{−ik}.

    Parameters
    ----------
    k : float or array_like
        Reduced frequency ωb/U = ωc/2U.

    Returns
    -------
    complex or ndarray
        S(k) e^{−ik}.
    """
    k = np.asarray(k, dtype=float)
    out = sears(k) * np.exp(-1j * k)
    return complex(out) if np.ndim(out) == 0 else out


def gust_lift_coefficient(k, w0_over_u: float = 1.0, reference: str = "le"):
    """Complex amplitude of C_l for a gust of amplitude ``w0_over_u`` at the leading edge or the mid-chord.

    C_l = Re[amplitude · e^{iωt}] for the gust Re[w0 e^{iωt}] (positive up) there; C_l positive up.

    Parameters
    ----------
    k : float or array_like
        Reduced frequency ωc/2U.
    w0_over_u : float, optional
        w0/U.
    reference : str, optional
        ``"le"``: the gust at the leading edge, 2π (w0/U) S(k) e^{−ik}; ``"mid"``: at the mid-chord,
        2π (w0/U) S(k).

    Returns
    -------
    complex or ndarray
        The amplitude.

    Raises
    ------
    ValueError
        For any other ``reference``.
    """
    if reference == "le":
        return 2.0 * np.pi * w0_over_u * sears_le(k)
    if reference == "mid":
        return 2.0 * np.pi * w0_over_u * sears(k)
    raise ValueError(f"reference = {reference!r}: use 'le' or 'mid'")

"""The chord's discretisation: nodes, quadrature, and the linear maps of the Fourier solution.

Chord nodes (docs/formulation.md): θ_i = iπ/(N−1), i = 0…N−1, x_i = c(1 − cos θ_i)/2. The free
vortices' velocity is evaluated at the nodes only; everything else lives on a quadrature grid in θ:

* ``split=True`` (default scheme): Gauss–Legendre points on each piece of [0, π] between the slope
  jumps (the hinge), so the jump is integrated exactly rather than smeared. Smooth functions known
  at the nodes (the free vortices' velocity) are carried to the quadrature points by their cosine
  interpolant (DCT-I), which is spectrally accurate because such functions are even and 2π-periodic
  in θ.
* ``split=False`` (classic): the nodes themselves with the trapezoid rule.

Notes
-----
With W(θ) the normal velocity the bound sheet must induce (docs/formulation.md),

* A_0 = −(1/π)∫W/U dθ, A_n = (2/π)∫W/U cos nθ dθ  →  ``A = project @ W_q / U``;
* γ(θ) sin θ = 2U Σ A_n b_n(θ)  →  ``gamma_sin`` (b_0 = 1 + cos θ, b_n = sin nθ sin θ);
* ∫_0^x γ dx' = cU Σ A_n g_n(θ)  →  ``circ`` (g_0 = θ + sin θ, g_1 = (θ − ½ sin 2θ)/2,
  g_n = ½[sin(n−1)θ/(n−1) − sin(n+1)θ/(n+1)]).

The bound sheet is lumped into N−1 panel vortices at the panel midpoints for the velocity it
induces on the free vortices: Γ_panel = cU ``panel_circ`` @ A.
"""

from __future__ import annotations

import numpy as np

__all__ = ["ChordGrid", "break_angle"]


def break_angle(xc: float) -> float:
    """θ of a chord fraction x/c: x/c = (1 − cos θ)/2.

    Parameters
    ----------
    xc : float
        Chord fraction x/c in [0, 1], from the leading edge.

    Returns
    -------
    float
        θ = arccos(1 − 2 x/c) [rad], in [0, π].
    """
    return float(np.arccos(1.0 - 2.0 * xc))


def _circ_basis(theta: np.ndarray, m: int) -> np.ndarray:
    """The bound-circulation basis g_0 … g_m at the angles ``theta`` (one row per angle).

    g_0 = θ + sin θ, g_1 = (θ − ½ sin 2θ)/2, g_n = ½[sin(n−1)θ/(n−1) − sin(n+1)θ/(n+1)], so that
    ∫_0^x γ dx' = cU Σ A_n g_n(θ) (module docstring).
    """
    g = np.empty((theta.size, m + 1))
    g[:, 0] = theta + np.sin(theta)
    if m >= 1:
        g[:, 1] = 0.5 * (theta - 0.5 * np.sin(2 * theta))
    for n in range(2, m + 1):
        g[:, n] = 0.5 * (np.sin((n - 1) * theta) / (n - 1) - np.sin((n + 1) * theta) / (n + 1))
    return g


class ChordGrid:
    """Nodes, quadrature points and the precomputed matrices of the thin-aerofoil solution.

    Parameters
    ----------
    n_nodes : int
        N, the number of chord nodes (also the Gauss–Legendre order of each piece with ``split``).
    n_fourier : int
        M: the coefficients are A_0 … A_M.
    breaks : sequence of float, optional
        Chord fractions of slope jumps, e.g. the hinge; with ``split`` the quadrature is split there.
    split : bool, optional
        The quadrature scheme (see the module docstring): Gauss–Legendre pieces with DCT-I
        interpolation (True, default) or the nodes with the trapezoid rule (False).

    Attributes
    ----------
    theta, xc : ndarray
        The nodes, θ_i and x_i/c.
    theta_q, weight_q, xc_q, sin_q : ndarray
        The quadrature points, their weights in θ, their x/c and sin θ.
    interp : ndarray
        Values at the nodes → values at the quadrature points (identity without ``split``).
    project : ndarray, (M+1, n_q)
        W/U at the quadrature points → A.
    project_nodes : ndarray
        W/U at the nodes (smooth part) → A directly (``project @ interp``).
    gamma_sin : ndarray, (n_q, M+1)
        A → γ sin θ / (2U) at the quadrature points (the basis b_n).
    circ : ndarray, (n_q, M+1)
        A → ∫_0^x γ dx' / (cU) at the quadrature points (the basis g_n).
    panel_circ : ndarray, (N−1, M+1)
        A → the panel vortices' Γ / (cU).
    xc_panel : ndarray
        The panel midpoints' x/c.

    Notes
    -----
    All arrays are read-only after construction; positions are chord fractions (multiply by c).
    """

    def __init__(self, n_nodes: int, n_fourier: int, breaks=(), split: bool = True):
        n, m = int(n_nodes), int(n_fourier)
        self.n_nodes, self.n_fourier = n, m
        self.theta = np.linspace(0.0, np.pi, n)
        self.xc = 0.5 * (1.0 - np.cos(self.theta))
        cuts = sorted(break_angle(b) for b in breaks if 0.0 < b < 1.0) if split else []
        self.split = bool(split)

        if split:
            edges = [0.0, *cuts, np.pi]
            gx, gw = np.polynomial.legendre.leggauss(n)
            tq, wq = [], []
            for a, b in zip(edges[:-1], edges[1:]):
                tq.append(0.5 * (b - a) * gx + 0.5 * (a + b))
                wq.append(0.5 * (b - a) * gw)
            self.theta_q = np.concatenate(tq)
            self.weight_q = np.concatenate(wq)
            self.interp = self._dct_interpolation(self.theta, self.theta_q)
        else:
            self.theta_q = self.theta.copy()
            w = np.full(n, np.pi / (n - 1))
            w[0] = w[-1] = 0.5 * np.pi / (n - 1)
            self.weight_q = w
            self.interp = np.eye(n)
        self.xc_q = 0.5 * (1.0 - np.cos(self.theta_q))
        self.sin_q = np.sin(self.theta_q)

        k = np.arange(m + 1)
        cos_nq = np.cos(np.outer(k, self.theta_q))  # (M+1, n_q)
        self.project = (2.0 / np.pi) * cos_nq * self.weight_q  # A_n rows, n >= 1
        self.project[0] = -self.weight_q / np.pi
        # W at the nodes (smooth part) → A directly
        self.project_nodes = self.project @ self.interp

        self.gamma_sin = np.empty((self.theta_q.size, m + 1))
        self.gamma_sin[:, 0] = 1.0 + np.cos(self.theta_q)
        for j in range(1, m + 1):
            self.gamma_sin[:, j] = np.sin(j * self.theta_q) * self.sin_q
        self.circ = _circ_basis(self.theta_q, m)

        circ_nodes = _circ_basis(self.theta, m)
        self.panel_circ = circ_nodes[1:] - circ_nodes[:-1]  # (N−1, M+1)
        self.xc_panel = 0.5 * (self.xc[1:] + self.xc[:-1])
        for a in (self.theta, self.xc, self.theta_q, self.weight_q, self.interp, self.xc_q, self.sin_q,
                  self.project, self.project_nodes, self.gamma_sin, self.circ, self.panel_circ, self.xc_panel):
            a.setflags(write=False)

    @staticmethod
    def _dct_interpolation(theta_nodes: np.ndarray, theta_out: np.ndarray) -> np.ndarray:
        """Matrix mapping values at uniform θ nodes on [0, π] to their cosine interpolant at θ_out.

        Parameters
        ----------
        theta_nodes : ndarray
            The uniform nodes θ_j = jπ/(n−1).
        theta_out : ndarray
            Where the interpolant is wanted.

        Returns
        -------
        ndarray, (theta_out.size, theta_nodes.size)
            The DCT-I of the node values followed by the cosine series at ``theta_out``.
        """
        n = theta_nodes.size
        k = np.arange(n)
        w = np.ones(n)
        w[0] = w[-1] = 0.5
        dct = (2.0 / (n - 1)) * np.cos(np.outer(k, theta_nodes)) * w  # (k, j)
        dct[0] *= 0.5
        dct[-1] *= 0.5
        return np.cos(np.outer(theta_out, k)) @ dct

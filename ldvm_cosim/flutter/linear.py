"""Linear flutter of the typical section: Theodorsen's exact theory and Jones' state-space approximation.

Both solvers use one implementation of the aerodynamics, the operators of
:func:`ldvm_cosim.theory.theodorsen.theodorsen_operators` (Theodorsen's signs: h down, P down), and the
structure of :class:`ldvm_cosim.structure.parameters.SectionParameters` (same signs, ``heave_up=False``).

Non-dimensional equations, τ = ω_α t, U* = U/(bω_α), q = [h/b, α(, β)]:

    M q_ττ + C q_τ + K q = (1/(πμ)) [−M_a q_ττ − U* B_a q_τ − U*² K_a q + U*² r (C ∗ Q)]

with M, C, K the structural matrices, (M_a, B_a, K_a, r, Q) Theodorsen's, Q = q0·q + q1·q_τ/U*, and
"C ∗" the lag of the circulation: Theodorsen's C(k) for harmonic motion (exact), or Jones' two
exponentials of Wagner's function as two aerodynamic states (approximate).

**Exact (Theodorsen).** Harmonic motion q = Re[q̂ e^{iΩτ}], Ω = ω/ω_α = kU*, k = ωb/U. With the
k-method's artificial structural damping g (stiffness K(1 + ig)),

    K λ q̂ = [M + A(k)/(πμk²)] q̂,       λ = (1 + ig)/Ω²,   A(k) = aero_matrix(k)

gives, for each k, the speed U* = Ω/k, the frequency Ω = 1/√Re λ and the damping g = Im λ/Re λ
needed for neutral oscillation (g > 0: the section is unstable without it). The flutter point is the
lowest speed at which a branch's g crosses zero from below; it is refined by root finding on
the branch (viscous damping ζ = 0), or, with viscous damping, by solving the complex flutter
determinant det[−Ω²M + iΩC + K − (U*²/(πμ))A(k)] = 0 for (U*, k).

**Jones.** Wagner's φ(s) ≈ 1 − A1 e^{−b1 s} − A2 e^{−b2 s} (s = Ut/b) gives two states x_i with
dx_i/ds = −b_i x_i + Q/U and the effective downwash (1 − A1 − A2) Q/U + A1 b1 x1 + A2 b2 x2; the
system z = [q, q_τ, x1, x2] is linear, ż = A(U*) z, and flutter is where the first eigenvalue crosses
into the right half plane.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from scipy.optimize import brentq, fsolve, linear_sum_assignment

from ..structure.parameters import SectionParameters
from ..theory.theodorsen import AeroOperators, aero_matrix, theodorsen_operators
from ..theory.wagner import WAGNER_JONES

__all__ = [
    "FlutterResult",
    "VgCurves",
    "RootLocus",
    "aero_operators",
    "vg_curves",
    "flutter_exact",
    "divergence_speed",
    "jones_state_matrix",
    "jones_root_locus",
    "flutter_jones",
]


@dataclass(frozen=True)
class VgCurves:
    """k-method (V–g, V–ω) data: one column per branch, branches tracked by continuity in k.

    Attributes
    ----------
    k : ndarray, shape (n,)
        Reduced frequencies ωb/U, decreasing.
    speed : ndarray, shape (n, m)
        U* = U/(bω_α).
    damping : ndarray, shape (n, m)
        The structural damping g needed for harmonic motion.
    frequency : ndarray, shape (n, m)
        ω/ω_α.
    """

    k: np.ndarray
    speed: np.ndarray
    damping: np.ndarray
    frequency: np.ndarray


@dataclass(frozen=True)
class RootLocus:
    """Eigenvalues of the Jones state-space model against U*.

    Only the structural (oscillatory) branches are kept, tracked by continuity; an eigenvalue
    λ = σ + iΩ is in units of ω_α (time τ = ω_α t).

    Attributes
    ----------
    speed : ndarray, shape (n,)
        U* = U/(bω_α).
    eigenvalues : ndarray of complex, shape (n, m)
        λ per speed and branch.
    """

    speed: np.ndarray
    eigenvalues: np.ndarray

    @property
    def frequency(self) -> np.ndarray:
        """|Ω| = ω/ω_α of each eigenvalue."""
        return np.abs(self.eigenvalues.imag)

    @property
    def damping_ratio(self) -> np.ndarray:
        """The damping ratio −σ/|λ| of each eigenvalue."""
        return -self.eigenvalues.real / np.abs(self.eigenvalues)


@dataclass(frozen=True)
class FlutterResult:
    """A flutter point.

    Attributes
    ----------
    flutter_speed : float
        U*_F = U/(bω_α).
    reduced_frequency : float
        k = ωb/U.
    frequency_ratio : float
        ω/ω_α.
    mode : ndarray of complex
        The complex flutter mode q̂ = [h/b (down), α(, β)], normalised to α̂ = 1.
    method : str
        "theodorsen" or "jones".
    curves : VgCurves or RootLocus or None
        The V–g data (:class:`VgCurves`) or the root locus (:class:`RootLocus`) when requested, else None.
    divergence_speed : float or None
        The static divergence speed U*_D (:func:`divergence_speed`; None if the section does not diverge).
    """

    flutter_speed: float
    reduced_frequency: float
    frequency_ratio: float
    mode: np.ndarray
    method: str
    curves: VgCurves | RootLocus | None = None
    divergence_speed: float | None = None


def aero_operators(params: SectionParameters) -> AeroOperators:
    """Theodorsen's operators for the section's pivot a and hinge c (None without a flap).

    Parameters
    ----------
    params : SectionParameters
        The section.

    Returns
    -------
    AeroOperators
        :func:`ldvm_cosim.theory.theodorsen.theodorsen_operators` for ``params.a``, ``params.c``
        (Theodorsen's signs: h down, P down).
    """
    return theodorsen_operators(params.a, params.c)


# --------------------------------------------------------------------------------------------------
# Exact theory: k-method and flutter determinant
# --------------------------------------------------------------------------------------------------


def _aero(k: float, ops: AeroOperators, lift_deficiency):
    """The aerodynamic matrix A(k), with ``lift_deficiency(k)`` for C(k) when given."""
    ck = None if lift_deficiency is None else lift_deficiency(k)
    return aero_matrix(k, ops, ck)[0]


def _k_method_eigs(k: float, params: SectionParameters, ops: AeroOperators, lift_deficiency=None):
    """Eigenvalues λ = (1 + ig)/Ω² and eigenvectors of K⁻¹[M + A(k)/(πμk²)] at reduced frequency k."""
    total = _aero(k, ops, lift_deficiency)
    rhs = params.mass_matrix() + total / (math.pi * params.mu * k * k)
    lam, vec = np.linalg.eig(np.linalg.solve(params.stiffness_matrix(), rhs))
    return lam, vec


def _lam_to_vgw(lam: np.ndarray, k: float):
    """Speed U* = Ω/k, damping g = Im λ/Re λ and frequency Ω = 1/√Re λ of the eigenvalues λ at k.

    NaN where Re λ ≤ 0 (no real frequency there).
    """
    re = lam.real
    with np.errstate(invalid="ignore", divide="ignore"):
        omega = np.where(re > 0, 1.0 / np.sqrt(np.abs(re)), np.nan)
        # Re λ ≤ 0 has no real frequency: no point of a V–g curve (and g = Im/Re changes sign there
        # through a pole, which is not a crossing of g = 0)
        g = np.where(re > 0, lam.imag / re, np.nan)
    return omega / k, g, omega


def _track(previous: np.ndarray, current: np.ndarray, vec: np.ndarray):
    """Reorder ``current`` (and the columns of ``vec``) to follow ``previous`` by nearest distance."""
    cost = np.abs(previous[:, None] - current[None, :]) / (np.abs(previous[:, None]) + 1e-30)
    _, cols = linear_sum_assignment(cost)
    return current[cols], vec[:, cols]


def vg_curves(params: SectionParameters, k=None, lift_deficiency=None) -> VgCurves:
    """V–g and V–ω data of the k-method (undamped structure, ζ ignored; g is the damping needed).

    Branches are tracked by continuity.

    Parameters
    ----------
    params : SectionParameters
        The section.
    k : array_like of float, optional
        Reduced frequencies ωb/U (> 0) to evaluate, sorted internally in decreasing order (increasing
        speed); default 600 points log-spaced from 10 to 0.002.
    lift_deficiency : callable, optional
        A function k ↦ C(k) replacing Theodorsen's (for example
        :func:`ldvm_cosim.theory.wagner.exponential_lift_deficiency`, Jones' approximation).

    Returns
    -------
    VgCurves
        The curves, one column per branch.

    Raises
    ------
    ValueError
        If a reduced frequency is not > 0.
    """
    if k is None:
        k = np.geomspace(10.0, 0.002, 600)
    k = np.sort(np.asarray(k, dtype=float))[::-1]
    if np.any(k <= 0):
        raise ValueError("the reduced frequencies k must be > 0")
    ops = aero_operators(params)
    n = params.ndof
    lam_all = np.empty((k.size, n), dtype=complex)
    prev = None
    for i, kk in enumerate(k):
        lam, vec = _k_method_eigs(kk, params, ops, lift_deficiency)
        if prev is not None:
            lam, vec = _track(prev, lam, vec)
        lam_all[i] = lam
        prev = lam
    speed = np.empty((k.size, n))
    damping = np.empty((k.size, n))
    freq = np.empty((k.size, n))
    for i, kk in enumerate(k):
        speed[i], damping[i], freq[i] = _lam_to_vgw(lam_all[i], kk)
    return VgCurves(k=k, speed=speed, damping=damping, frequency=freq)


def _branch_g(k, params, ops, target, lift_deficiency=None):
    """g and λ of the branch nearest to ``target`` at reduced frequency k (and its eigenvector)."""
    lam, vec = _k_method_eigs(k, params, ops, lift_deficiency)
    j = int(np.argmin(np.abs(lam - target) / abs(target)))
    return lam[j].imag / lam[j].real, lam[j], vec[:, j]


def _flutter_matrix(speed, k, params, ops, lift_deficiency=None):
    """The flutter matrix D = −Ω²M + iΩC + K − (U*²/(πμ))A(k), Ω = kU*."""
    omega = k * speed
    total = _aero(k, ops, lift_deficiency)
    return (
        -(omega**2) * params.mass_matrix()
        + 1j * omega * params.damping_matrix()
        + params.stiffness_matrix()
        - (speed**2 / (math.pi * params.mu)) * total
    )


def divergence_speed(params: SectionParameters) -> float | None:
    """Static divergence speed U*_D = U/(bω_α) of the section, or None if it never diverges.

    At zero frequency the lag is complete (C(0) = 1) and the flutter matrix reduces to
    K − (U*²/(πμ)) A(0), with A(0) the real steady aerodynamic stiffness; divergence is the lowest
    U* at which it is singular: U*² = πμ/λ for the largest real positive eigenvalue λ of K⁻¹A(0).
    Structural damping plays no part.

    Parameters
    ----------
    params : SectionParameters
        The section.

    Returns
    -------
    float or None
        U*_D, or None when K⁻¹A(0) has no real positive eigenvalue.

    Notes
    -----
    For the two-degree-of-freedom section this is U*_D² = μ r_α²/(1 + 2a) (a > −½), the classical
    result.
    """
    ops = aero_operators(params)
    a0 = aero_matrix(0.0, ops, 1.0)[0].real
    lam = np.linalg.eigvals(np.linalg.solve(params.stiffness_matrix(), a0))
    real = lam[(np.abs(lam.imag) <= 1e-12 * np.max(np.abs(lam))) & (lam.real > 0)].real
    if real.size == 0:
        return None
    return float(math.sqrt(math.pi * params.mu / real.max()))


def _has_viscous_damping(params: SectionParameters) -> bool:
    """Whether the section's viscous damping matrix C is nonzero (some ζ ≠ 0)."""
    return bool(np.any(params.damping_matrix() != 0.0))


def flutter_exact(
    params: SectionParameters, k=None, return_curves: bool = False, lift_deficiency=None
) -> FlutterResult:
    """Flutter speed and frequency of the section with Theodorsen's exact unsteady aerodynamics.

    The k-method sweep (:func:`vg_curves`, grid ``k``) brackets every crossing of g = 0 from
    negative to positive with increasing speed; each crossing is refined by Brent's method in k on its
    branch, and the lowest speed is the flutter point. With viscous damping (ζ ≠ 0), the undamped
    crossings are followed, by continuation in the damping, to roots of the complex flutter
    determinant in (U*, k), and the lowest is kept (a branch that is stable without damping is
    assumed to stay stable with it).

    Parameters
    ----------
    params : SectionParameters
        The section.
    k : array_like of float, optional
        The k-method grid, as for :func:`vg_curves`.
    return_curves : bool, optional
        Keep the V–g data in the result's ``curves``.
    lift_deficiency : callable, optional
        Replaces C(k) as in :func:`vg_curves` (a check of the Jones state space: with Jones' C(k) this
        method must give :func:`flutter_jones`'s answer).

    Returns
    -------
    FlutterResult
        The flutter point (``method`` "theodorsen"), with the divergence speed.

    Raises
    ------
    RuntimeError
        If no branch becomes unstable in the swept range (the message gives the divergence speed when
        the section diverges statically), or if no crossing survives the structural damping.
    """
    curves = vg_curves(params, k, lift_deficiency)
    ops = aero_operators(params)
    kk, g = curves.k, curves.damping
    candidates = []
    for j in range(g.shape[1]):
        for i in range(kk.size - 1):
            g0, g1 = g[i, j], g[i + 1, j]
            if not (np.isfinite(g0) and np.isfinite(g1)):
                continue
            if g0 < 0.0 <= g1:
                # target: the tracked eigenvalue at the left end of the bracket
                target = 1.0 / curves.frequency[i, j] ** 2 * (1.0 + 1j * g0)
                ka, kb = kk[i], kk[i + 1]

                def fun(x, target=target):
                    return _branch_g(x, params, ops, target, lift_deficiency)[0]

                try:
                    k_f = brentq(fun, kb, ka, xtol=1e-13, rtol=1e-13)
                except ValueError:
                    continue
                g_f, lam, vec = _branch_g(k_f, params, ops, target, lift_deficiency)
                if not (lam.real > 0 and abs(g_f) <= 1e-8):  # a pole of g or another branch, not a root
                    continue
                omega = 1.0 / math.sqrt(lam.real)
                candidates.append((omega / k_f, k_f, omega, vec))
    u_div = divergence_speed(params)
    if not candidates:
        if u_div is not None:
            raise RuntimeError(f"no flutter crossing found in the k range swept; the section diverges statically "
                               f"at U* = {u_div:.6g} (divergence_speed)")
        raise RuntimeError("no flutter crossing found in the k range swept; widen k")
    if _has_viscous_damping(params):
        damped = []
        for speed0, k0, _, _ in candidates:
            try:
                speed, k_f, vec = _damped_crossing(params, ops, speed0, k0, lift_deficiency)
            except RuntimeError:  # this crossing disappears with the damping
                continue
            damped.append((speed, k_f, k_f * speed, vec))
        if not damped:
            raise RuntimeError("no flutter crossing survives the structural damping")
        candidates = damped
    speed, k_f, omega, vec = min(candidates, key=lambda c: c[0])

    mode = vec / vec[1]
    return FlutterResult(
        flutter_speed=float(speed),
        reduced_frequency=float(k_f),
        frequency_ratio=float(omega),
        mode=mode,
        method="theodorsen",
        curves=curves if return_curves else None,
        divergence_speed=u_div,
    )


def _damped_crossing(params, ops, speed0, k0, lift_deficiency=None):
    """Follow the flutter point from the undamped section to the damped one.

    The damping ratios are scaled by t from 0 to 1 (continuation), solving the flutter determinant at
    each step from the previous point, halving the step when the solve fails; flutter speeds can
    move far with a little damping (a mild flap flutter does), out of reach of a single solve.

    Returns
    -------
    tuple
        (U*, k, null vector) of the damped section.

    Raises
    ------
    RuntimeError
        If the step falls below 1e-4 (the crossing disappears with the damping).
    """
    t, step = 0.0, 0.125
    speed, k_f, vec = speed0, k0, None
    while t < 1.0:
        t_next = min(1.0, t + step)
        scaled = replace(
            params,
            zeta_h=params.zeta_h * t_next,
            zeta_alpha=params.zeta_alpha * t_next,
            zeta_beta=params.zeta_beta * t_next,
        )
        try:
            speed_n, k_n, vec_n = _solve_determinant(scaled, ops, speed, k_f, lift_deficiency)
        except RuntimeError:
            step *= 0.5
            if step < 1e-4:
                raise
            continue
        speed, k_f, vec, t = speed_n, k_n, vec_n, t_next
        step = min(0.25, 1.5 * step)
    return speed, k_f, vec


def _solve_determinant(params, ops, speed0, k0, lift_deficiency=None):
    """Solve det D(U*, k) = 0 (two real unknowns) from (speed0, k0); returns (U*, k, null vector).

    Raises ``RuntimeError`` unless U* > 0, k > 0 and |det D| ≤ 1e-9 times Hadamard's bound.
    """
    scale = abs(np.linalg.det(params.stiffness_matrix()))

    def eqs(x):
        d = np.linalg.det(_flutter_matrix(x[0], x[1], params, ops, lift_deficiency)) / scale
        return [d.real, d.imag]

    sol, _, _, msg = fsolve(eqs, [speed0, k0], full_output=True, xtol=1e-12)
    speed, k_f = float(sol[0]), float(sol[1])
    d = _flutter_matrix(speed, k_f, params, ops, lift_deficiency)
    # converged when det D is negligible against Hadamard's bound (the product of the row norms)
    hadamard = float(np.prod(np.linalg.norm(d, axis=1)))
    if not (speed > 0 and k_f > 0 and abs(np.linalg.det(d)) <= 1e-9 * hadamard):
        raise RuntimeError(f"flutter determinant did not converge: {msg}")
    _, _, vh = np.linalg.svd(d)
    return speed, k_f, np.conj(vh[-1])


# --------------------------------------------------------------------------------------------------
# Jones' approximation: aerodynamic state space
# --------------------------------------------------------------------------------------------------


def jones_state_matrix(params: SectionParameters, speed: float, terms=WAGNER_JONES) -> np.ndarray:
    """State matrix A of ż = A z, z = [q, q_τ, x1, x2], τ = ω_α t, at U* = ``speed`` > 0.

    Structural and aerodynamic matrices as in the module docstring.

    Parameters
    ----------
    params : SectionParameters
        The section.
    speed : float
        U* = U/(bω_α), > 0.
    terms : sequence of (float, float), optional
        ((A1, b1), (A2, b2)): the exponentials of Wagner's approximation (Jones by default).

    Returns
    -------
    ndarray, shape (2n + len(terms), 2n + len(terms))
        A, with n the section's number of degrees of freedom.

    Raises
    ------
    ValueError
        If ``speed`` is not > 0.
    """
    if not speed > 0:
        raise ValueError(f"speed U* = {speed!r}: must be > 0")
    ops = aero_operators(params)
    n = params.ndof
    nlag = len(terms)
    mu_pi = math.pi * params.mu
    amps = np.array([t[0] for t in terms])
    rates = np.array([t[1] for t in terms])
    direct = 1.0 - amps.sum()

    m_eff = params.mass_matrix() + ops.mass / mu_pi
    c_eff = params.damping_matrix() + speed * ops.damping / mu_pi
    k_eff = params.stiffness_matrix() + speed**2 * ops.stiffness / mu_pi
    # circulatory force (U*²/πμ) r Q_eff, Q_eff = direct (q0 q + q1 q_τ/U*) + Σ A_i b_i x_i
    f = speed**2 / mu_pi
    k_eff = k_eff - f * direct * np.outer(ops.r, ops.q0)
    c_eff = c_eff - f * direct * np.outer(ops.r, ops.q1) / speed
    lag_coupling = f * np.outer(ops.r, amps * rates)  # n × nlag

    minv = np.linalg.inv(m_eff)
    size = 2 * n + nlag
    a = np.zeros((size, size))
    a[:n, n : 2 * n] = np.eye(n)
    a[n : 2 * n, :n] = -minv @ k_eff
    a[n : 2 * n, n : 2 * n] = -minv @ c_eff
    a[n : 2 * n, 2 * n :] = minv @ lag_coupling
    # dx_i/dτ = U*(−b_i x_i + q0·q) + q1·q_τ
    for i in range(nlag):
        row = 2 * n + i
        a[row, :n] = speed * ops.q0
        a[row, n : 2 * n] = ops.q1
        a[row, row] = -speed * rates[i]
    return a


def _oscillatory(eig: np.ndarray, n: int) -> np.ndarray:
    """The n eigenvalues with Im > 0 of largest |Im| (the structural branches), by frequency."""
    upper = eig[eig.imag > 1e-9]
    upper = upper[np.argsort(-upper.imag)][:n]
    return upper[np.argsort(upper.imag)]


def jones_root_locus(params: SectionParameters, speeds, terms=WAGNER_JONES) -> RootLocus:
    """Eigenvalues of the structural branches of the Jones model at each U* in ``speeds`` (> 0).

    Parameters
    ----------
    params : SectionParameters
        The section.
    speeds : array_like of float
        U* values, > 0.
    terms : sequence of (float, float), optional
        As for :func:`jones_state_matrix`.

    Returns
    -------
    RootLocus
        Branches tracked by continuity; NaN where a branch became real (divergence-like).
    """
    speeds = np.asarray(speeds, dtype=float)
    n = params.ndof
    out = np.full((speeds.size, n), np.nan + 0j)
    prev = None
    for i, u in enumerate(speeds):
        eig = _oscillatory(np.linalg.eigvals(jones_state_matrix(params, u, terms)), n)
        if eig.size < n:  # a branch became real (divergence-like); pad
            eig = np.concatenate([eig, np.full(n - eig.size, np.nan + 0j)])
        if prev is not None and np.all(np.isfinite(prev)) and np.all(np.isfinite(eig)):
            _, cols = linear_sum_assignment(np.abs(prev[:, None] - eig[None, :]))
            eig = eig[cols]
        out[i] = eig
        prev = eig
    return RootLocus(speed=speeds, eigenvalues=out)


def _max_real(params, speed, terms):
    """The largest real part of the eigenvalues of the Jones state matrix at U* = ``speed``."""
    return float(np.max(np.linalg.eigvals(jones_state_matrix(params, speed, terms)).real))


def flutter_jones(
    params: SectionParameters,
    u_max: float = 20.0,
    n_scan: int = 400,
    terms=WAGNER_JONES,
    return_curves: bool = False,
) -> FlutterResult:
    """Flutter speed of the section with Jones' two-lag approximation of Wagner's function.

    Scans U* on a grid from u_max/n_scan to ``u_max`` for the first speed at which the largest real
    part of the eigenvalues of :func:`jones_state_matrix` becomes positive, then refines it by
    Brent's method. The frequency is the imaginary part of that eigenvalue (ω/ω_α), and
    k = (ω/ω_α)/U*; a zero frequency means a real eigenvalue crossed (static divergence), which this
    function reports like a flutter point.

    Parameters
    ----------
    params : SectionParameters
        The section.
    u_max : float, optional
        The highest U* scanned.
    n_scan : int, optional
        The number of scan speeds.
    terms : sequence of (float, float), optional
        As for :func:`jones_state_matrix`.
    return_curves : bool, optional
        Keep the root locus on the scan grid in the result's ``curves``.

    Returns
    -------
    FlutterResult
        The flutter point (``method`` "jones"), with the divergence speed.

    Raises
    ------
    RuntimeError
        If the section is stable up to ``u_max``, or already unstable at the first scan speed.
    """
    speeds = np.linspace(u_max / n_scan, u_max, n_scan)
    growth = np.array([_max_real(params, u, terms) for u in speeds])
    unstable = np.nonzero(growth > 0.0)[0]
    if unstable.size == 0:
        raise RuntimeError(f"no flutter up to U* = {u_max}; raise u_max")
    i = int(unstable[0])
    if i == 0:
        raise RuntimeError(f"unstable already at U* = {speeds[0]}; lower the first scan speed")
    speed = brentq(lambda u: _max_real(params, u, terms), speeds[i - 1], speeds[i], xtol=1e-13, rtol=1e-13)
    a = jones_state_matrix(params, speed, terms)
    eig, vec = np.linalg.eig(a)
    j = int(np.argmax(eig.real + 1e-9 * np.sign(eig.imag)))  # the Im > 0 member of the pair
    omega = abs(eig[j].imag)
    n = params.ndof
    mode = vec[:n, j] / vec[1, j]
    if eig[j].imag < 0:
        mode = np.conj(mode)
    curves = jones_root_locus(params, speeds, terms) if return_curves else None
    return FlutterResult(
        flutter_speed=float(speed),
        reduced_frequency=float(omega / speed),
        frequency_ratio=float(omega),
        mode=mode,
        method="jones",
        curves=curves,
        divergence_speed=divergence_speed(params),
    )

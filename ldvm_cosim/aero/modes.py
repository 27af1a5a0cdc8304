"""Mode shapes φ(x/c) of a flexible camber line: built-in families, tables and callables.

A flexible foil's camber deformation is η_def(x, t) = c Σ_j q_j(t) φ_j(x/c) (positive up), with
the shapes φ_j given in ``SolverConfig(modes=...)``. Each entry is one of

* a built-in family, a dict usable in case files (or a :class:`Builtin`):

  - ``{"kind": "polynomial", "n": n}`` — φ = (x/c)ⁿ (n = 0: uniform, a heave; n = 1: a rotation
    about the leading edge);
  - ``{"kind": "chebyshev", "n": n}`` — φ = T_n(2x/c − 1) (T_2: a parabolic camber);
  - ``{"kind": "beam", "n": n, "support": s}`` — the n-th elastic mode of a uniform
    Euler–Bernoulli beam along the chord, ``s`` one of ``"clamped_le"`` (a cantilever clamped at
    the leading edge, free at the trailing edge: cos βL cosh βL = −1), ``"free_free"`` (both ends
    free, rigid-body modes excluded: cos βL cosh βL = 1) and ``"clamped_pivot"`` (clamped at the
    pivot x_p: two cantilevers of lengths x_p and c − x_p; the modes of both, in order of rising
    frequency (β/L)², each deflecting one side only). The eigenvalues βL are the roots of the
    characteristic equations (scipy's ``brentq``); n ≤ :data:`BEAM_MAX_N`.

* a table ``(x_over_c, eta_over_c)``: a cubic spline through the points (scipy's ``CubicSpline``,
  not-a-knot ends), which must cover 0 ≤ x/c ≤ 1 (or a :class:`Table`);
* a vectorised callable x/c → φ (or a :class:`Callable`, which may carry its derivative).

Notes
-----
Every built-in shape is normalised to max |φ| = 1 on the chord, with φ > 0 at the trailing edge
(for ``clamped_pivot`` modes of the forward side: φ > 0 at the leading edge); tables and callables
are used as given. Slopes dφ/d(x/c) are analytic for built-ins and splines; for a callable
without a derivative they are central finite differences with step :data:`FD_STEP` (one-sided,
second order, within a step of either end), error O(FD_STEP²) plus round-off of order
1e-16 / FD_STEP relative to φ.

A configuration must stay hashable and serialisable: built-ins and tables are written out in full
by :meth:`ModeShape.as_dict`; a callable cannot be, and is written as ``{"kind": "callable",
"name": ...}`` (its qualified name, or the name given to :class:`Callable`). Such a description
cannot be read back into a configuration (``from_spec`` refuses it), and two solvers whose
callables have the same name are taken to have the same configuration by ``set_state``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Callable as _CallableType

import numpy as np

__all__ = ["ModeShape", "Builtin", "Table", "Callable", "from_spec", "beam_eigenvalue", "BEAM_MAX_N",
           "BEAM_SUPPORTS", "FD_STEP"]

#: Highest beam mode offered: beyond it cosh βx − σ sinh βx loses digits to cancellation.
BEAM_MAX_N = 6
BEAM_SUPPORTS = ("clamped_le", "clamped_pivot", "free_free")
#: Finite-difference step (in x/c) for the slope of a callable given without its derivative.
FD_STEP = 1e-5
_KINDS = ("polynomial", "chebyshev", "beam")


class ModeShape:
    """Interface of one mode shape φ(x/c).

    A shape offers ``values(xc, pivot)``, ``slopes(xc, pivot)`` (dφ/d(x/c)), ``as_dict()`` (its
    plain-data description) and ``breaks``.

    Attributes
    ----------
    breaks : tuple of float
        Chord fractions where the slope jumps.
    """

    breaks: tuple = ()

    def values(self, xc: np.ndarray, pivot: float) -> np.ndarray:  # pragma: no cover
        """φ at chord fractions ``xc``.

        Parameters
        ----------
        xc : ndarray
            Chord fractions x/c.
        pivot : float
            x_p/c (for shapes that depend on it).

        Returns
        -------
        ndarray
            φ (dimensionless; η_def = c Σ q_j φ_j, positive up).
        """
        raise NotImplementedError

    def slopes(self, xc: np.ndarray, pivot: float) -> np.ndarray:  # pragma: no cover
        """dφ/d(x/c) at chord fractions ``xc`` (parameters as :meth:`values`)."""
        raise NotImplementedError

    def as_dict(self) -> dict:  # pragma: no cover
        """The shape's plain-data description (module docstring)."""
        raise NotImplementedError


# ------------------------------------------------------------------------------------- beams
def _cantilever_eq(b):
    """The cantilever's characteristic function of β (zero at its eigenvalues)."""
    return math.cos(b) + 1.0 / math.cosh(b)  # cos β cosh β + 1 = 0, divided by cosh β


def _free_free_eq(b):
    """The free–free beam's characteristic function of β (zero at its eigenvalues)."""
    return math.cos(b) - 1.0 / math.cosh(b)  # cos β cosh β − 1 = 0, divided by cosh β


@lru_cache(maxsize=None)
def beam_eigenvalue(support: str, k: int) -> float:
    """βL of the k-th (1-based) elastic mode of a uniform beam.

    Parameters
    ----------
    support : str
        ``"cantilever"`` (clamped–free, 1.8751, 4.6941, …) or ``"free_free"`` (4.7300, 7.8532, …).
    k : int
        The mode number, from 1.

    Returns
    -------
    float
        βL (dimensionless), a root of the characteristic equation found by
        ``scipy.optimize.brentq`` in its bracket [(k−1)π, kπ] (cantilever) or [kπ, (k+1)π]
        (free–free).

    Raises
    ------
    ValueError
        For another ``support``.
    """
    from scipy.optimize import brentq

    if support == "cantilever":
        return float(brentq(_cantilever_eq, (k - 1) * math.pi, k * math.pi, xtol=1e-15, rtol=1e-15))
    if support == "free_free":
        return float(brentq(_free_free_eq, k * math.pi, (k + 1) * math.pi, xtol=1e-15, rtol=1e-15))
    raise ValueError(f"beam_eigenvalue: support = {support!r}")


def _cantilever(s, b):
    """Cantilever shape and its derivative d/ds at s = distance from the clamp / length (0…1)."""
    sigma = (math.cosh(b) + math.cos(b)) / (math.sinh(b) + math.sin(b))
    bs = b * s
    phi = np.cosh(bs) - np.cos(bs) - sigma * (np.sinh(bs) - np.sin(bs))
    dphi = b * (np.sinh(bs) + np.sin(bs) - sigma * (np.cosh(bs) - np.cos(bs)))
    return phi, dphi


def _free_free(s, b):
    """Free–free beam shape and its derivative d/ds at s = distance from the leading end / length."""
    sigma = (math.cosh(b) - math.cos(b)) / (math.sinh(b) - math.sin(b))
    bs = b * s
    phi = np.cosh(bs) + np.cos(bs) - sigma * (np.sinh(bs) + np.sin(bs))
    dphi = b * (np.sinh(bs) - np.sin(bs) - sigma * (np.cosh(bs) + np.cos(bs)))
    return phi, dphi


def _pivot_mode(n: int, pivot: float):
    """(side, k) of the n-th mode of a beam clamped at x_p.

    side is +1 aft, −1 forward, k the side's cantilever mode number; the modes are ordered by
    (β_k / L_side)², the aft side first on a tie.
    """
    cands = []
    for side, length in ((1, 1.0 - pivot), (-1, pivot)):
        if length <= 0.0:
            continue
        for k in range(1, n + 1):
            cands.append(((beam_eigenvalue("cantilever", k) / length) ** 2, -side, side, k))
    cands.sort()
    _, _, side, k = cands[n - 1]
    return side, k


@dataclass(frozen=True)
class Builtin(ModeShape):
    """A built-in shape (module docstring).

    Parameters
    ----------
    kind : str
        "polynomial", "chebyshev" or "beam".
    n : int
        The order: 0…20 for polynomials and Chebyshev polynomials, 1…:data:`BEAM_MAX_N` for beams.
    support : str or None, optional
        For beams, one of :data:`BEAM_SUPPORTS`; None for the others.

    Raises
    ------
    ValueError
        For an unknown kind, a non-integer or out-of-range ``n``, or a wrong ``support``.
    """

    kind: str
    n: int
    support: str | None = None

    def __post_init__(self):
        if self.kind not in _KINDS:
            raise ValueError(f"mode kind = {self.kind!r}: must be one of {_KINDS}, a table (x, eta) or a callable")
        if isinstance(self.n, bool) or not isinstance(self.n, (int, np.integer)):
            raise ValueError(f"mode {self.kind} n = {self.n!r}: must be an integer")
        object.__setattr__(self, "n", int(self.n))
        if self.kind == "beam":
            if self.support not in BEAM_SUPPORTS:
                raise ValueError(f"mode beam support = {self.support!r}: must be one of {BEAM_SUPPORTS}")
            if not 1 <= self.n <= BEAM_MAX_N:
                raise ValueError(f"mode beam n = {self.n!r}: must be 1…{BEAM_MAX_N} (elastic modes)")
        else:
            if self.support is not None:
                raise ValueError(f"mode {self.kind} support = {self.support!r}: only beams have a support")
            if not 0 <= self.n <= 20:
                raise ValueError(f"mode {self.kind} n = {self.n!r}: must be 0…20")

    def _raw(self, xc, pivot):
        """The unnormalised shape and its slope d/d(x/c) at ``xc``."""
        xc = np.asarray(xc, dtype=float)
        if self.kind == "polynomial":
            n = self.n
            phi = xc**n
            dphi = n * xc ** (n - 1) if n > 0 else np.zeros_like(xc)
            return phi, dphi
        if self.kind == "chebyshev":
            xi = 2.0 * xc - 1.0
            t = np.polynomial.chebyshev.Chebyshev.basis(self.n)
            return t(xi), 2.0 * t.deriv()(xi)
        if self.support == "clamped_le":
            return _cantilever(xc, beam_eigenvalue("cantilever", self.n))
        if self.support == "free_free":
            return _free_free(xc, beam_eigenvalue("free_free", self.n))
        side, k = _pivot_mode(self.n, pivot)
        b = beam_eigenvalue("cantilever", k)
        length = (1.0 - pivot) if side > 0 else pivot
        s = side * (xc - pivot) / length
        on = s > 0.0
        phi, dphi = _cantilever(np.where(on, s, 0.0), b)
        return np.where(on, phi, 0.0), np.where(on, dphi * side / length, 0.0)

    @lru_cache(maxsize=None)
    def _scale(self, pivot: float) -> float:
        """1 / max |φ| on the chord, signed so that φ > 0 at the free end (module docstring)."""
        if self.kind != "beam":
            return 1.0
        s = np.linspace(0.0, 1.0, 4001)
        phi = self._raw(s, pivot)[0]
        big = float(np.max(np.abs(phi)))
        end = phi[-1]
        if self.support == "clamped_pivot" and _pivot_mode(self.n, pivot)[0] < 0:
            end = phi[0]
        return math.copysign(1.0 / big, end)

    def values(self, xc, pivot=0.25):
        """φ at ``xc``, normalised (module docstring)."""
        return self._scale(float(pivot)) * self._raw(xc, float(pivot))[0]

    def slopes(self, xc, pivot=0.25):
        """dφ/d(x/c) at ``xc``, analytic."""
        return self._scale(float(pivot)) * self._raw(xc, float(pivot))[1]

    def as_dict(self):
        """``{"kind": ..., "n": ...}``, with ``"support"`` for beams."""
        d = {"kind": self.kind, "n": self.n}
        if self.support is not None:
            d["support"] = self.support
        return d


@dataclass(frozen=True)
class Table(ModeShape):
    """A tabulated shape: the cubic spline (not-a-knot) through (``x``, ``eta``).

    Parameters
    ----------
    x : sequence of float
        x/c, strictly increasing and covering [0, 1]; at least 4 points.
    eta : sequence of float
        φ at those points, as many as ``x``.

    Raises
    ------
    ValueError
        If the lengths differ or are below 4, a value is not finite, or ``x`` is not strictly
        increasing or does not cover [0, 1].
    """

    x: tuple
    eta: tuple
    _spline: object = field(default=None, init=False, repr=False, compare=False, hash=False)

    def __post_init__(self):
        x = np.asarray(self.x, dtype=float).ravel()
        e = np.asarray(self.eta, dtype=float).ravel()
        if x.shape != e.shape or x.size < 4:
            raise ValueError(f"mode table: x and eta must have equal lengths >= 4 (got {x.size}, {e.size})")
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(e))):
            raise ValueError("mode table: x and eta must be finite")
        if not np.all(np.diff(x) > 0):
            raise ValueError("mode table: x must be strictly increasing")
        if x[0] > 1e-12 or x[-1] < 1.0 - 1e-12:
            raise ValueError(f"mode table: x/c must cover [0, 1] (got [{x[0]!r}, {x[-1]!r}])")
        from scipy.interpolate import CubicSpline

        object.__setattr__(self, "x", tuple(float(v) for v in x))
        object.__setattr__(self, "eta", tuple(float(v) for v in e))
        object.__setattr__(self, "_spline", CubicSpline(x, e))

    def values(self, xc, pivot=0.25):
        """φ at ``xc``, from the spline."""
        return self._spline(np.asarray(xc, dtype=float))

    def slopes(self, xc, pivot=0.25):
        """dφ/d(x/c) at ``xc``, the spline's derivative."""
        return self._spline(np.asarray(xc, dtype=float), 1)

    def as_dict(self):
        """``{"kind": "table", "x": [...], "eta": [...]}``, the table in full."""
        return {"kind": "table", "x": list(self.x), "eta": list(self.eta)}


@dataclass(frozen=True)
class Callable(ModeShape):
    """A shape given by a vectorised callable ``func(xc) -> φ``.

    Equal when the callables are the same objects.

    Parameters
    ----------
    func : callable
        ``func(xc) -> φ``.
    derivative : callable or None, optional
        ``derivative(xc) -> dφ/d(x/c)`` (else finite differences, see the module docstring).
    name : str or None, optional
        Its description in ``as_dict`` (default: the callable's qualified name).
    breaks : tuple of float, optional
        Chord fractions where dφ/d(x/c) jumps (the solver's quadrature is split there, as at a
        hinge); each in (0, 1).

    Raises
    ------
    ValueError
        If a break is outside (0, 1) or ``func`` or ``derivative`` is not callable.
    """

    func: _CallableType
    derivative: _CallableType | None = None
    name: str | None = None
    breaks: tuple = ()

    def __post_init__(self):
        object.__setattr__(self, "breaks", tuple(float(b) for b in self.breaks))
        if not all(0.0 < b < 1.0 for b in self.breaks):
            raise ValueError(f"mode callable: breaks = {self.breaks!r} must lie in (0, 1)")
        if not callable(self.func) or (self.derivative is not None and not callable(self.derivative)):
            raise ValueError(f"mode callable: {self.func!r} (derivative {self.derivative!r}) is not callable")
        if self.name is None:
            mod = getattr(self.func, "__module__", None) or ""
            qual = getattr(self.func, "__qualname__", None) or type(self.func).__name__
            object.__setattr__(self, "name", f"{mod}.{qual}" if mod else qual)

    def _call(self, f, xc):
        """``f(xc)`` as a float array of the shape of ``xc``; ``ValueError`` if not finite."""
        xc = np.asarray(xc, dtype=float)
        v = np.asarray(f(xc), dtype=float)
        if v.shape != xc.shape:
            v = np.broadcast_to(v, xc.shape).copy()
        if not np.all(np.isfinite(v)):
            raise ValueError(f"mode callable {self.name}: non-finite values on the chord")
        return v

    def values(self, xc, pivot=0.25):
        """φ at ``xc``."""
        return self._call(self.func, xc)

    def slopes(self, xc, pivot=0.25):
        """dφ/d(x/c) at ``xc``: the derivative, else finite differences (module docstring)."""
        if self.derivative is not None:
            return self._call(self.derivative, xc)
        xc = np.asarray(xc, dtype=float)
        h = FD_STEP
        f = self.func
        central = (self._call(f, xc + h) - self._call(f, xc - h)) / (2.0 * h)
        lo, hi = xc < h, xc > 1.0 - h
        if np.any(lo):
            x = xc[lo]
            central[lo] = (-3.0 * self._call(f, x) + 4.0 * self._call(f, x + h) - self._call(f, x + 2 * h)) / (2 * h)
        if np.any(hi):
            x = xc[hi]
            central[hi] = (3.0 * self._call(f, x) - 4.0 * self._call(f, x - h) + self._call(f, x - 2 * h)) / (2 * h)
        return central

    def as_dict(self):
        """``{"kind": "callable", "name": ...}`` (with ``"breaks"`` if any): it cannot be read back."""
        d = {"kind": "callable", "name": self.name}
        if self.breaks:
            d["breaks"] = list(self.breaks)
        return d


def from_spec(spec, index: int = 0) -> ModeShape:
    """One ``SolverConfig.modes`` entry as a :class:`ModeShape` (module docstring).

    Parameters
    ----------
    spec : ModeShape, dict, callable or tuple
        A shape, a built-in or table dict, a vectorised callable or a table
        ``(x_over_c, eta_over_c)``.
    index : int, optional
        The entry's index, for the error message.

    Returns
    -------
    ModeShape
        The shape.

    Raises
    ------
    ValueError
        Naming ``SolverConfig.modes[index]`` for anything else (a callable's description included).
    """
    where = f"SolverConfig.modes[{index}]"
    try:
        if isinstance(spec, ModeShape):
            return spec
        if isinstance(spec, dict):
            d = dict(spec)
            kind = d.pop("kind", None)
            if kind == "table":
                return Table(d.pop("x"), d.pop("eta"))
            if kind == "callable":
                raise ValueError(f"a callable mode ({d.get('name')!r}) cannot be rebuilt from its description: "
                                 "give the callable itself")
            extra = set(d) - {"n", "support"}
            if extra:
                raise ValueError(f"unknown keys {sorted(extra)}")
            if "n" not in d:
                raise ValueError("missing 'n'")
            return Builtin(kind, d["n"], d.get("support"))
        if isinstance(spec, str):
            raise ValueError("give a built-in mode as a dict, e.g. {'kind': 'chebyshev', 'n': 2}")
        if callable(spec):
            return Callable(spec)
        if isinstance(spec, (tuple, list)) and len(spec) == 2:
            return Table(spec[0], spec[1])
    except (ValueError, TypeError, KeyError) as exc:
        raise ValueError(f"{where} = {spec!r}: {exc}") from None
    raise ValueError(f"{where} = {spec!r}: give a dict (built-in), a table (x_over_c, eta_over_c) or a callable")

"""The aerofoil's own camber line η_af(x): flat plate, NACA 4-digit, or from a coordinate file.

Thin-aerofoil theory uses only the camber line. Every camber line here works in chord fractions
(x/c from 0 at the leading edge to 1 at the trailing edge, η/c up positive) and the solver scales
by the chord. Thickness is ignored.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.interpolate import PchipInterpolator

__all__ = ["CamberLine", "FlatPlate", "Naca4", "CoordinateCamber", "camber_from_spec"]


class CamberLine:
    """Interface of a camber line: ``eta(xc)`` and ``slope(xc)`` for x/c in [0, 1].

    Attributes
    ----------
    name : str
        A name for messages and records.
    breaks : tuple of float
        The chord fractions where the slope (or curvature) is not smooth, so quadrature can split
        there.
    """

    name: str = "camber"
    breaks: tuple[float, ...] = ()

    def eta(self, xc: np.ndarray) -> np.ndarray:  # pragma: no cover - interface
        """The camber η/c (up positive) at chord fractions ``xc``.

        Parameters
        ----------
        xc : array_like
            x/c in [0, 1], from the leading edge.

        Returns
        -------
        ndarray
            η/c, the shape of ``xc``.
        """
        raise NotImplementedError

    def slope(self, xc: np.ndarray) -> np.ndarray:  # pragma: no cover - interface
        """The slope dη/dx (dimensionless, up positive) at chord fractions ``xc``.

        Parameters
        ----------
        xc : array_like
            x/c in [0, 1], from the leading edge.

        Returns
        -------
        ndarray
            dη/dx, the shape of ``xc``.
        """
        raise NotImplementedError

    @property
    def is_flat(self) -> bool:
        """Whether the camber line is the chord line itself (η ≡ 0)."""
        return False


@dataclass(frozen=True)
class FlatPlate(CamberLine):
    """The flat plate: η ≡ 0, slope ≡ 0, no breaks."""
    name: str = "flat"

    def eta(self, xc):
        """Zeros of the shape of ``xc``."""
        return np.zeros_like(np.asarray(xc, dtype=float))

    def slope(self, xc):
        """Zeros of the shape of ``xc``."""
        return np.zeros_like(np.asarray(xc, dtype=float))

    @property
    def is_flat(self) -> bool:
        """Always True."""
        return True


@dataclass(frozen=True)
class Naca4(CamberLine):
    """NACA 4-digit mean line: maximum camber m (fraction of chord) at p (fraction of chord).

    Parameters
    ----------
    m : float
        Maximum camber, a fraction of the chord (the first digit / 100).
    p : float
        Its chordwise position, a fraction of the chord (the second digit / 10); must be > 0 when
        m > 0.
    name : str, optional
        Default "NACA"; :func:`camber_from_spec` sets the full code.

    Notes
    -----
    η/c = m/p² (2px − x²) for x < p and m/(1 − p)² ((1 − 2p) + 2px − x²) aft of it (x = x/c); the
    curvature jumps at p, which is therefore its break.
    """

    m: float
    p: float
    name: str = "NACA"

    @property
    def breaks(self):
        """(p,) when cambered (the curvature jumps there), else ()."""
        return (self.p,) if self.m > 0 else ()

    @property
    def is_flat(self) -> bool:
        """True when m = 0."""
        return self.m == 0.0

    def eta(self, xc):
        """η/c at chord fractions ``xc`` (the two parabolas, meeting at p).

        Parameters
        ----------
        xc : array_like
            x/c, from the leading edge.

        Returns
        -------
        ndarray
            η/c, up positive.
        """
        x = np.asarray(xc, dtype=float)
        m, p = self.m, self.p
        if m == 0.0:
            return np.zeros_like(x)
        fore = m / p**2 * (2 * p * x - x**2)
        aft = m / (1 - p) ** 2 * ((1 - 2 * p) + 2 * p * x - x**2)
        return np.where(x < p, fore, aft)

    def slope(self, xc):
        """dη/dx at chord fractions ``xc``: 2m/p² (p − x) fore of p, 2m/(1 − p)² (p − x) aft.

        Parameters
        ----------
        xc : array_like
            x/c, from the leading edge.

        Returns
        -------
        ndarray
            The slope, up positive.
        """
        x = np.asarray(xc, dtype=float)
        m, p = self.m, self.p
        if m == 0.0:
            return np.zeros_like(x)
        fore = 2 * m / p**2 * (p - x)
        aft = 2 * m / (1 - p) ** 2 * (p - x)
        return np.where(x < p, fore, aft)


class CoordinateCamber(CamberLine):
    """Camber line from an aerofoil coordinate file.

    The mean of the upper and lower surfaces, normalised so that the leading edge is (0, 0) and the
    trailing edge (1, 0).

    Parameters
    ----------
    path : str or Path
        A coordinate file, Selig (one loop TE→upper→LE→lower→TE) or Lednicer (counts line, then
        upper LE→TE and lower LE→TE).

    Raises
    ------
    FileNotFoundError
        If there is no such file.
    ValueError
        If the file holds fewer than 6 coordinate pairs or the coordinates span no chord.

    Notes
    -----
    The surfaces are interpolated linearly at 201 cosine-spaced stations, their mean is sheared so
    that the chord line LE–TE is horizontal, and the result is a monotone cubic (PCHIP) interpolant.
    """

    def __init__(self, path: str | Path):
        path = Path(path)
        if not path.is_file():
            raise FileNotFoundError(f"SolverConfig.foil = {str(path)!r}: no such coordinate file")
        self.name = path.name
        upper, lower = _read_surfaces(path)
        xs = 0.5 * (1 - np.cos(np.linspace(0.0, np.pi, 201)))
        yu = np.interp(xs, upper[:, 0], upper[:, 1])
        yl = np.interp(xs, lower[:, 0], lower[:, 1])
        camber = 0.5 * (yu + yl)
        camber -= camber[0] + (camber[-1] - camber[0]) * xs  # chord line LE–TE horizontal
        self._interp = PchipInterpolator(xs, camber)
        self._deriv = self._interp.derivative()

    @property
    def is_flat(self) -> bool:
        """True when every coefficient of the interpolant is below 1e-14."""
        return bool(np.all(np.abs(self._interp.c) < 1e-14))

    def eta(self, xc):
        """η/c at chord fractions ``xc`` (clipped to [0, 1])."""
        return self._interp(np.clip(np.asarray(xc, dtype=float), 0.0, 1.0))

    def slope(self, xc):
        """dη/dx at chord fractions ``xc`` (clipped to [0, 1])."""
        return self._deriv(np.clip(np.asarray(xc, dtype=float), 0.0, 1.0))


def _read_surfaces(path: Path):
    """Read a Selig or Lednicer coordinate file into (upper, lower) surfaces.

    Each surface is sorted by x, normalised so that x runs from 0 at the leading edge to 1 at the
    trailing edge (y scaled by the same chord), with repeated x removed. Lines that are not two
    numbers (headers) are skipped; a Lednicer file is recognised by its first row of point counts.
    Raises ``ValueError`` (naming ``SolverConfig.foil``) for fewer than 6 pairs or a zero chord.
    """
    rows = []
    for line in path.read_text().splitlines():
        parts = line.replace(",", " ").split()
        if len(parts) < 2:
            continue
        try:
            rows.append((float(parts[0]), float(parts[1])))
        except ValueError:
            continue  # header line
    pts = np.array(rows, dtype=float)
    if pts.shape[0] < 6:
        raise ValueError(f"SolverConfig.foil = {str(path)!r}: fewer than 6 coordinate pairs found")
    if pts[0, 0] > 1.5 and pts[0, 1] > 1.5:  # Lednicer: first row holds the point counts
        nu, nl = int(pts[0, 0]), int(pts[0, 1])
        body = pts[1:]
        upper, lower = body[:nu], body[nu : nu + nl]
    else:  # Selig loop
        i_le = int(np.argmin(pts[:, 0]))
        upper, lower = pts[: i_le + 1][::-1], pts[i_le:]
    x_le = min(upper[:, 0].min(), lower[:, 0].min())
    x_te = max(upper[:, 0].max(), lower[:, 0].max())
    scale = x_te - x_le
    if not scale > 0:
        raise ValueError(f"SolverConfig.foil = {str(path)!r}: the coordinates span no chord")
    out = []
    for surf in (upper, lower):
        s = surf[np.argsort(surf[:, 0], kind="stable")]
        s = np.column_stack([(s[:, 0] - x_le) / scale, s[:, 1] / scale])
        _, keep = np.unique(s[:, 0], return_index=True)
        out.append(s[keep])
    return out[0], out[1]


_NACA = re.compile(r"^(?:NACA)?\s*(\d)(\d)(\d\d)$", re.IGNORECASE)


def camber_from_spec(spec: str) -> CamberLine:
    """The camber line that a ``SolverConfig.foil`` string names.

    Parameters
    ----------
    spec : str
        "flat" (also "flatplate", "flat_plate", "plate") → :class:`FlatPlate`; "NACA2412" / "2412"
        (case, spaces and hyphens ignored) → :class:`Naca4`; anything else → a coordinate file path
        (:class:`CoordinateCamber`).

    Returns
    -------
    CamberLine

    Raises
    ------
    ValueError
        For a cambered NACA 4-digit code with p = 0, or a coordinate file that cannot be read.
    FileNotFoundError
        If the path names no file.
    """
    s = spec.strip()
    if s.lower() in ("flat", "flatplate", "flat_plate", "plate"):
        return FlatPlate()
    m = _NACA.match(s.replace("-", "").replace(" ", ""))
    if m:
        mm, pp = int(m.group(1)), int(m.group(2))
        if mm > 0 and pp == 0:
            raise ValueError(f"SolverConfig.foil = {spec!r}: a cambered NACA 4-digit code needs p > 0")
        c = Naca4(m=mm / 100.0, p=pp / 10.0 if mm else 0.0)
        object.__setattr__(c, "name", f"NACA{m.group(1)}{m.group(2)}{m.group(3)}")
        return c
    return CoordinateCamber(s)

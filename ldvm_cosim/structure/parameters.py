"""Typical-section structural parameters in the classical non-dimensional set.

The typical section (Theodorsen 1935; Theodorsen & Garrick, NACA Report 685, 1940) is a rigid aerofoil
of semichord b on a heave spring and a torsion spring at the elastic axis (our pivot), optionally with a
flap on a torsion spring at the hinge. Per unit span:

    m      mass of the whole section (aerofoil + flap)            [kg/m]
    S_α    = m x_α b   static moment about the elastic axis       [kg]
    I_α    = m r_α² b² inertia about the elastic axis (incl. flap) [kg·m]
    S_β    = m x_β b   flap static moment about the hinge          [kg]
    I_β    = m r_β² b² flap inertia about the hinge                [kg·m]
    K_h = m ω_h²,  K_α = I_α ω_α²,  K_β = I_β ω_β²                 (uncoupled natural frequencies)

Non-dimensional parameters (all lengths in semichords b, measured from mid-chord, positive aft):

    mu         = m / (πρb²)          mass ratio (NACA 685 uses κ = 1/mu)
    a          elastic axis (pivot) position                     pivot x_p/c = (1 + a)/2
    x_alpha    centre of gravity aft of the elastic axis
    r_alpha2   r_α² = I_α/(m b²)
    omega_h    ω_h/ω_α
    c          hinge position (None: no flap)                    hinge x_b/c = (1 + c)/2
    x_beta     flap centre of gravity aft of the hinge, weighted by the flap's share of the mass
    r_beta2    r_β² = I_β/(m b²)
    omega_beta ω_β/ω_α
    zeta_h, zeta_alpha, zeta_beta   viscous damping ratios of the uncoupled modes

The degrees of freedom are q = [h/b, α, β] (only [h/b, α] without a flap); α nose-up and β
trailing-edge down, [rad]. The classical equations use h positive **down** (Theodorsen's sign); the
project (docs/formulation.md §1) uses h positive **up**. Every matrix method takes ``heave_up``: False (default) for
Theodorsen's sign, True for the project's, which flips the sign of the heave–pitch and heave–flap
couplings (the matrices are T·M·T with T = diag(−1, 1, 1)). With time τ = ω_α t the equations are

    M q_ττ + C q_τ + K q = Q / (m b² ω_α²),      Q = [F_h b, M_α, M_β]

where F_h is the aerodynamic force in the heave direction and M_α, M_β the moments about the elastic
axis and the hinge. Non-dimensional matrices (M over m b², C over m b² ω_α, K over m b² ω_α²):

    M = [[1,        x_α,               x_β              ],
         [x_α,      r_α²,              r_β² + (c − a)x_β],
         [x_β,      r_β² + (c − a)x_β, r_β²             ]]
    C = diag(2ζ_h ω_h/ω_α, 2ζ_α r_α², 2ζ_β r_β² ω_β/ω_α)
    K = diag((ω_h/ω_α)², r_α², r_β² (ω_β/ω_α)²)

The damping is that of each uncoupled oscillator (c_h = 2ζ_h m ω_h, c_α = 2ζ_α I_α ω_α,
c_β = 2ζ_β I_β ω_β), the definition of Lee, Price & Wong (1999) for the 2-DOF section.

References
----------
T. Theodorsen, "General theory of aerodynamic instability and the mechanism of flutter",
NACA Report 496 (1935).

T. Theodorsen and I. E. Garrick, "Mechanism of flutter: a theoretical and experimental
investigation of the flutter problem", NACA Report 685 (1940).

B. H. K. Lee, S. J. Price and Y. S. Wong, "Nonlinear aeroelastic analysis of airfoils:
bifurcation and chaos", Progress in Aerospace Sciences 35 (1999).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["SectionParameters", "DimensionalSection", "pivot_fraction", "hinge_fraction"]


def pivot_fraction(a: float) -> float:
    """Elastic axis a → pivot x_p/c from the leading edge: (1 + a)/2.

    Parameters
    ----------
    a : float
        Elastic axis position, semichords from mid-chord, positive aft.

    Returns
    -------
    float
        The pivot x_p/c, a chord fraction from the leading edge.
    """
    return 0.5 * (1.0 + a)


def hinge_fraction(c: float) -> float:
    """Hinge c → hinge x_b/c from the leading edge: (1 + c)/2.

    Parameters
    ----------
    c : float
        Hinge position, semichords from mid-chord, positive aft.

    Returns
    -------
    float
        The hinge x_b/c, a chord fraction from the leading edge.
    """
    return 0.5 * (1.0 + c)


@dataclass(frozen=True)
class DimensionalSection:
    """Dimensional properties per unit span implied by :class:`SectionParameters` (SI if inputs are).

    Parameters
    ----------
    semichord : float
        b [m].
    rho : float
        Fluid density ρ [kg/m³].
    mass : float
        m = μπρb², mass of the whole section (aerofoil + flap) [kg/m].
    static_moment_alpha : float
        S_α = m x_α b, about the elastic axis [kg].
    inertia_alpha : float
        I_α = m r_α² b², about the elastic axis, flap included [kg·m].
    static_moment_beta : float
        S_β = m x_β b, flap static moment about the hinge [kg] (0 without a flap).
    inertia_beta : float
        I_β = m r_β² b², flap inertia about the hinge [kg·m] (0 without a flap).
    stiffness_h : float
        K_h = m ω_h² [N/m²].
    stiffness_alpha : float
        K_α = I_α ω_α² [N·m/(m·rad)].
    stiffness_beta : float
        K_β = I_β ω_β² [N·m/(m·rad)].
    damping_h : float
        c_h = 2ζ_h m ω_h [N·s/m²].
    damping_alpha : float
        c_α = 2ζ_α I_α ω_α [N·m·s/(m·rad)].
    damping_beta : float
        c_β = 2ζ_β I_β ω_β [N·m·s/(m·rad)].

    Notes
    -----
    Lengths [m], masses [kg/m], static moments [kg], inertias [kg·m], stiffnesses: heave [N/m²],
    pitch and flap [N·m/(m·rad)], damping coefficients in the same units per second.
    """

    semichord: float
    rho: float
    mass: float
    static_moment_alpha: float
    inertia_alpha: float
    static_moment_beta: float
    inertia_beta: float
    stiffness_h: float
    stiffness_alpha: float
    stiffness_beta: float
    damping_h: float
    damping_alpha: float
    damping_beta: float


@dataclass(frozen=True)
class SectionParameters:
    """Non-dimensional typical section with optional flap (see the module docstring for symbols).

    Parameters
    ----------
    mu : float
        Mass ratio m/(πρb²), > 0 (NACA Report 685 uses κ = 1/mu).
    a : float
        Elastic axis (pivot), semichords from mid-chord, positive aft, in [−1, 1].
    x_alpha : float
        Centre of gravity aft of the elastic axis [semichords].
    r_alpha2 : float
        r_α² = I_α/(m b²), > 0 and > x_alpha².
    omega_h : float
        ω_h/ω_α, ≥ 0.
    c : float or None, optional
        Hinge, semichords from mid-chord, in (−1, 1); None (default): no flap.
    x_beta : float, optional
        Flap centre of gravity aft of the hinge [semichords], weighted by the flap's share of the mass.
    r_beta2 : float or None, optional
        r_β² = I_β/(m b²), > 0; required with a flap.
    omega_beta : float or None, optional
        ω_β/ω_α, ≥ 0; required with a flap.
    zeta_h, zeta_alpha, zeta_beta : float, optional
        Viscous damping ratios of the uncoupled modes (default 0).

    Raises
    ------
    ValueError
        If a parameter is not finite or out of its range, if a flap lacks ``r_beta2`` or
        ``omega_beta``, or if r_alpha2 ≤ x_alpha² (the inertia about the c.g. must be positive).
    """

    mu: float
    a: float
    x_alpha: float
    r_alpha2: float
    omega_h: float
    c: float | None = None
    x_beta: float = 0.0
    r_beta2: float | None = None
    omega_beta: float | None = None
    zeta_h: float = 0.0
    zeta_alpha: float = 0.0
    zeta_beta: float = 0.0

    def __post_init__(self):
        """Check every parameter; ``ValueError`` naming the first that is wrong."""
        for name in ("mu", "a", "x_alpha", "r_alpha2", "omega_h", "x_beta", "zeta_h", "zeta_alpha", "zeta_beta"):
            v = getattr(self, name)
            if not math.isfinite(v):
                raise ValueError(f"SectionParameters.{name} = {v!r}: must be finite")
        if self.mu <= 0:
            raise ValueError(f"SectionParameters.mu = {self.mu!r}: the mass ratio must be > 0")
        if self.r_alpha2 <= 0:
            raise ValueError(f"SectionParameters.r_alpha2 = {self.r_alpha2!r}: must be > 0")
        if self.omega_h < 0:
            raise ValueError(f"SectionParameters.omega_h = {self.omega_h!r}: must be >= 0")
        if not -1.0 <= self.a <= 1.0:
            raise ValueError(f"SectionParameters.a = {self.a!r}: must lie on the chord, in [-1, 1]")
        if self.c is not None:
            if not -1.0 < self.c < 1.0:
                raise ValueError(f"SectionParameters.c = {self.c!r}: the hinge must lie in (-1, 1)")
            if self.r_beta2 is None or self.omega_beta is None:
                raise ValueError("a flap (c given) needs r_beta2 and omega_beta")
            if not (self.r_beta2 > 0 and math.isfinite(self.r_beta2)):
                raise ValueError(f"SectionParameters.r_beta2 = {self.r_beta2!r}: must be > 0")
            if not (self.omega_beta >= 0 and math.isfinite(self.omega_beta)):
                raise ValueError(f"SectionParameters.omega_beta = {self.omega_beta!r}: must be >= 0")
        if self.r_alpha2 - self.x_alpha**2 <= 0:
            raise ValueError("r_alpha2 must exceed x_alpha²: the inertia about the c.g. must be positive")

    # ------------------------------------------------------------------ construction and geometry

    @classmethod
    def from_kappa(cls, kappa: float, **kwargs) -> "SectionParameters":
        """Build from NACA Report 685's density ratio κ = πρb²/m (mu = 1/κ).

        Parameters
        ----------
        kappa : float
            κ = πρb²/m.
        **kwargs
            The other fields of :class:`SectionParameters`.

        Returns
        -------
        SectionParameters
        """
        return cls(mu=1.0 / kappa, **kwargs)

    def without_flap(self) -> "SectionParameters":
        """The same wing with the flap locked: the 2-DOF (h, α) section.

        Returns
        -------
        SectionParameters
            mu, a, x_alpha, r_alpha2, omega_h, zeta_h and zeta_alpha of this section, no flap.
        """
        return SectionParameters(
            mu=self.mu,
            a=self.a,
            x_alpha=self.x_alpha,
            r_alpha2=self.r_alpha2,
            omega_h=self.omega_h,
            zeta_h=self.zeta_h,
            zeta_alpha=self.zeta_alpha,
        )

    @property
    def has_flap(self) -> bool:
        """Whether the section has a flap (``c`` given)."""
        return self.c is not None

    @property
    def ndof(self) -> int:
        """The number of degrees of freedom: 3 with a flap, else 2."""
        return 3 if self.has_flap else 2

    @property
    def kappa(self) -> float:
        """κ = πρb²/m = 1/mu."""
        return 1.0 / self.mu

    @property
    def pivot_fraction(self) -> float:
        """Pivot (elastic axis) x_p/c from the leading edge: (1 + a)/2."""
        return pivot_fraction(self.a)

    @property
    def hinge_fraction(self) -> float | None:
        """Hinge x_b/c from the leading edge: (1 + c)/2, or None without a flap."""
        return None if self.c is None else hinge_fraction(self.c)

    # ------------------------------------------------------------------ non-dimensional matrices

    def _signs(self, heave_up: bool) -> np.ndarray:
        """The diagonal of T: −1 for the heave when ``heave_up``, else all 1."""
        t = np.ones(self.ndof)
        if heave_up:
            t[0] = -1.0
        return t

    def mass_matrix(self, heave_up: bool = False) -> np.ndarray:
        """Structural mass matrix over m b² for q = [h/b, α(, β)] (symmetric, positive definite).

        Parameters
        ----------
        heave_up : bool, optional
            False (default): h positive down (Theodorsen's sign); True: h positive up (the project's),
            which flips the sign of the heave–pitch and heave–flap couplings (T·M·T, T = diag(−1, 1, 1)).

        Returns
        -------
        ndarray, (ndof, ndof)
            [[1, x_α, x_β], [x_α, r_α², r_β² + (c − a)x_β], [x_β, r_β² + (c − a)x_β, r_β²]], or its
            upper-left 2 × 2 block without a flap.
        """
        if self.has_flap:
            coupling = self.r_beta2 + (self.c - self.a) * self.x_beta
            m = np.array(
                [
                    [1.0, self.x_alpha, self.x_beta],
                    [self.x_alpha, self.r_alpha2, coupling],
                    [self.x_beta, coupling, self.r_beta2],
                ]
            )
        else:
            m = np.array([[1.0, self.x_alpha], [self.x_alpha, self.r_alpha2]])
        t = self._signs(heave_up)
        return m * np.outer(t, t)

    def stiffness_matrix(self) -> np.ndarray:
        """Structural stiffness matrix over m b² ω_α².

        Returns
        -------
        ndarray, (ndof, ndof)
            diag((ω_h/ω_α)², r_α², r_β² (ω_β/ω_α)²): diagonal, so the same for either heave sign.
        """
        diag = [self.omega_h**2, self.r_alpha2]
        if self.has_flap:
            diag.append(self.r_beta2 * self.omega_beta**2)
        return np.diag(diag)

    def damping_matrix(self) -> np.ndarray:
        """Structural viscous damping matrix over m b² ω_α² · (1/ω_α).

        Returns
        -------
        ndarray, (ndof, ndof)
            diag(2ζ_h ω_h/ω_α, 2ζ_α r_α², 2ζ_β r_β² ω_β/ω_α): diagonal, the same for either heave sign.
        """
        diag = [2.0 * self.zeta_h * self.omega_h, 2.0 * self.zeta_alpha * self.r_alpha2]
        if self.has_flap:
            diag.append(2.0 * self.zeta_beta * self.r_beta2 * self.omega_beta)
        return np.diag(diag)

    def natural_frequencies(self) -> np.ndarray:
        """Coupled in-vacuo natural frequencies.

        Returns
        -------
        ndarray
            ω/ω_α of the coupled modes without air, ascending.
        """
        w2 = np.linalg.eigvals(np.linalg.solve(self.mass_matrix(), self.stiffness_matrix()))
        return np.sort(np.sqrt(np.abs(w2.real)))

    # ------------------------------------------------------------------ dimensional properties

    def dimensional(self, semichord: float, omega_alpha: float, rho: float) -> DimensionalSection:
        """Masses, moments, inertias, stiffnesses and damping per unit span.

        Parameters
        ----------
        semichord : float
            b [length, e.g. m].
        omega_alpha : float
            The uncoupled pitch frequency ω_α [rad/s].
        rho : float
            Fluid density ρ [e.g. kg/m³].

        Returns
        -------
        DimensionalSection
            In SI units if the inputs are.
        """
        b = semichord
        m = self.mu * math.pi * rho * b * b
        i_alpha = m * self.r_alpha2 * b * b
        has = self.has_flap
        i_beta = m * self.r_beta2 * b * b if has else 0.0
        omega_h = self.omega_h * omega_alpha
        omega_beta = self.omega_beta * omega_alpha if has else 0.0
        return DimensionalSection(
            semichord=b,
            rho=rho,
            mass=m,
            static_moment_alpha=m * self.x_alpha * b,
            inertia_alpha=i_alpha,
            static_moment_beta=m * self.x_beta * b if has else 0.0,
            inertia_beta=i_beta,
            stiffness_h=m * omega_h**2,
            stiffness_alpha=i_alpha * omega_alpha**2,
            stiffness_beta=i_beta * omega_beta**2,
            damping_h=2.0 * self.zeta_h * m * omega_h,
            damping_alpha=2.0 * self.zeta_alpha * i_alpha * omega_alpha,
            damping_beta=2.0 * self.zeta_beta * i_beta * omega_beta,
        )

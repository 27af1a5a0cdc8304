"""Time-varying camber: the pluggable deformation of the camber line, η_def(x, t).

The solver asks a deformation only for these things, so that a new kind (modal camber shapes for a
flexible foil, say) needs no change in the solver:

Notes
-----
* ``breaks`` — chord fractions x/c where ∂η/∂x may jump (quadrature is split there);
* ``shape(xc, body)`` → (η/c, ∂η/∂x, ∂η/∂t / c) at chord fractions ``xc`` for the body state
  ``body`` (a :class:`~ldvm_cosim.aero.state.BodyState`); ∂η/∂t is in 1/time units times c, so the
  solver multiplies η and ∂η/∂t by the chord;
* ``force_weight(xc)`` → the weight w(x)/c of the generalised force conjugate to the deformation
  coordinate: the hinge moment is ∫ Δp w dx with w = (x_b − x) aft of the hinge;
* ``mode_weights(xc)`` → the weights φ_j(x/c) of the modal generalised forces, shape
  (n_modes, len(xc)) (no rows without modes): C_Qj = ∫ ΔC_p φ_j d(x/c);
* ``on_grid(xc_nodes, xc_q, xc_panel)`` → a function of the body state giving the six arrays the
  sub-step takes (η/c and ∂η/∂t / c at the nodes; η/c, ∂η/∂x, ∂η/∂t / c at the quadrature points;
  η/c at the panels). The default calls ``shape`` on each grid; :class:`Modes` tabulates its shapes
  on the grids once and then needs two small matrix products a step.

Modal camber (:class:`Modes`, :class:`FlapModes`): η_def(x, t) = c Σ_j q_j φ_j(x/c), so
∂η/∂x = Σ_j q_j φ_j'(x/c) and ∂η/∂t = c Σ_j q̇_j φ_j(x/c), with q = ``body.q``, q̇ = ``body.q_dot``
and the shapes of :mod:`.modes`. With a flap too, the two deformations add.

Conventions: η positive up; the flap angle β positive trailing-edge down, so aft of the hinge
η_def = (x_b − x) tan β (negative for β > 0), ∂η/∂x = −tan β, ∂η/∂t = (x_b − x) β̇ sec²β.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Deformation", "Rigid", "Flap", "Modes", "FlapModes", "deformation_for"]


class Deformation:
    """Interface of a camber deformation.

    The solver asks a deformation only for ``breaks``, ``shape``, ``force_weight``,
    ``mode_weights`` and ``on_grid`` (see the module docstring).

    Attributes
    ----------
    breaks : tuple of float
        Chord fractions x/c where ∂η/∂x may jump (quadrature is split there).
    n_modes : int
        The number of modal coordinates (0 without modes).
    """

    breaks: tuple[float, ...] = ()

    def shape(self, xc: np.ndarray, body) -> tuple[np.ndarray, np.ndarray, np.ndarray]:  # pragma: no cover
        """The deformation at chord fractions ``xc`` for a body state.

        Parameters
        ----------
        xc : ndarray
            Chord fractions x/c.
        body : BodyState
            The body state (:class:`~ldvm_cosim.aero.state.BodyState`).

        Returns
        -------
        eta : ndarray
            η/c, positive up.
        slope : ndarray
            ∂η/∂x.
        rate : ndarray
            (∂η/∂t)/c [1/time unit]; the solver multiplies η and ∂η/∂t by the chord.
        """
        raise NotImplementedError

    def force_weight(self, xc: np.ndarray) -> np.ndarray:  # pragma: no cover
        """The weight w(x)/c of the generalised force conjugate to the deformation coordinate.

        Parameters
        ----------
        xc : ndarray
            Chord fractions x/c.

        Returns
        -------
        ndarray
            w/c at ``xc``: the hinge moment is ∫ Δp w dx with w = (x_b − x) aft of the hinge.
        """
        raise NotImplementedError

    n_modes: int = 0

    def mode_weights(self, xc: np.ndarray) -> np.ndarray:
        """The weights φ_j(x/c) of the modal generalised forces.

        Parameters
        ----------
        xc : ndarray
            Chord fractions x/c.

        Returns
        -------
        ndarray
            φ_j at ``xc``, shape (n_modes, len(xc)); no rows unless the deformation has modes.
        """
        return np.zeros((0, np.asarray(xc).shape[0]))

    def on_grid(self, xc_nodes: np.ndarray, xc_q: np.ndarray, xc_panel: np.ndarray):
        """The deformation on three fixed grids, as a function of the body state.

        Parameters
        ----------
        xc_nodes, xc_q, xc_panel : ndarray
            Chord fractions of the nodes, the quadrature points and the panels.

        Returns
        -------
        callable
            ``body -> (η_n, rate_n, η_q, slope_q, rate_q, η_p)`` (each over c as in ``shape``).
        """

        def deform(body):
            eta_n, _, rate_n = self.shape(xc_nodes, body)
            eta_q, slope_q, rate_q = self.shape(xc_q, body)
            return eta_n, rate_n, eta_q, slope_q, rate_q, self.shape(xc_panel, body)[0]

        return deform


@dataclass(frozen=True)
class Rigid(Deformation):
    """No deformation: η_def = 0; the generalised force is identically zero."""

    def shape(self, xc, body):
        """Zeros for η/c, ∂η/∂x and (∂η/∂t)/c."""
        z = np.zeros_like(xc)
        return z, z, z

    def force_weight(self, xc):
        """Zero."""
        return np.zeros_like(xc)


@dataclass(frozen=True)
class Flap(Deformation):
    """A plain trailing-edge flap hinged at x_b/c = ``hinge``, rotating rigidly by β (TE down +).

    Parameters
    ----------
    hinge : float
        x_b/c.

    Notes
    -----
    Aft of the hinge η_def = (x_b − x) tan β (negative for β > 0), ∂η/∂x = −tan β,
    ∂η/∂t = (x_b − x) β̇ sec²β; zero ahead of it.
    """

    hinge: float

    @property
    def breaks(self):
        """The hinge."""
        return (self.hinge,)

    def shape(self, xc, body):
        """η/c, ∂η/∂x and (∂η/∂t)/c of the flap deflection ``body.beta`` at rate ``body.beta_dot``."""
        aft = xc > self.hinge
        arm = np.where(aft, self.hinge - xc, 0.0)  # (x_b − x)/c aft of the hinge, 0 ahead
        t = np.tan(body.beta)
        sec2 = 1.0 + t * t
        eta = arm * t
        slope = np.where(aft, -t, 0.0)
        rate = arm * body.beta_dot * sec2
        return eta, slope, rate

    def force_weight(self, xc):
        """(x_b − x)/c aft of the hinge, 0 ahead: the hinge moment's weight."""
        return np.where(xc > self.hinge, self.hinge - xc, 0.0)


@dataclass(frozen=True)
class Modes(Deformation):
    """Modal camber η_def = c Σ q_j φ_j(x/c) (module docstring).

    Parameters
    ----------
    shapes : tuple of ModeShape
        The :class:`~.modes.ModeShape` of each mode.
    pivot : float, optional
        x_p/c (for shapes that depend on it).
    """

    shapes: tuple
    pivot: float = 0.25

    @property
    def n_modes(self) -> int:
        """The number of modes."""
        return len(self.shapes)

    @property
    def breaks(self):
        """The shapes' breaks, sorted, without repeats."""
        return tuple(sorted({b for m in self.shapes for b in m.breaks}))

    def _tables(self, xc):
        """φ_j and φ_j' at ``xc``, each of shape (n_modes, len(xc))."""
        phi = np.array([m.values(xc, self.pivot) for m in self.shapes], dtype=float).reshape(self.n_modes, -1)
        dphi = np.array([m.slopes(xc, self.pivot) for m in self.shapes], dtype=float).reshape(self.n_modes, -1)
        return phi, dphi

    def shape(self, xc, body):
        """η/c = Σ q_j φ_j, ∂η/∂x = Σ q_j φ_j' and (∂η/∂t)/c = Σ q̇_j φ_j at ``xc``."""
        phi, dphi = self._tables(np.asarray(xc, dtype=float))
        q = np.array(body.q, dtype=float)
        qd = np.array(body.q_dot, dtype=float)
        return q @ phi, q @ dphi, qd @ phi

    def force_weight(self, xc):
        """Zero (no flap: the modal forces are weighted by :meth:`mode_weights`)."""
        return np.zeros_like(np.asarray(xc, dtype=float))

    def mode_weights(self, xc):
        """φ_j at ``xc``, shape (n_modes, len(xc))."""
        return np.ascontiguousarray(self._tables(np.asarray(xc, dtype=float))[0])

    def table(self, xc_nodes, xc_q, xc_panel) -> np.ndarray:
        """The modal table of three grids: φ_j on the nodes, the quadrature points and the panels,
        then φ_j' on the quadrature points.

        Parameters
        ----------
        xc_nodes, xc_q, xc_panel : ndarray
            Chord fractions of the nodes, the quadrature points and the panels.

        Returns
        -------
        ndarray
            One row a mode. [q; q̇] times it gives η/c and ∂η/∂x (row 0) and (∂η/∂t)/c (row 1);
            the solver hands it to the compiled sub-step, which does that product.
        """
        return np.ascontiguousarray(np.concatenate(
            [self._tables(np.concatenate([xc_nodes, xc_q, xc_panel]))[0],
             self._tables(np.asarray(xc_q, dtype=float))[1]], axis=1))

    def on_grid(self, xc_nodes, xc_q, xc_panel):
        """As :meth:`Deformation.on_grid`, from the shapes tabulated once (:meth:`table`)."""
        n_n, n_q, n_p = len(xc_nodes), len(xc_q), len(xc_panel)
        table = self.table(xc_nodes, xc_q, xc_panel)
        m = self.n_modes
        i_q, i_p, i_s = n_n, n_n + n_q, n_n + n_q + n_p
        dot = np.dot

        def deform(body):
            qq = np.empty((2, m))
            qq[0] = body.q
            qq[1] = body.q_dot
            out = dot(qq, table)
            eta, rate = out[0], out[1]
            return eta[:i_q], rate[:i_q], eta[i_q:i_p], eta[i_s:], rate[i_q:i_p], eta[i_p:i_s]

        return deform


@dataclass(frozen=True)
class FlapModes(Deformation):
    """A flap and modal camber together.

    Their deformations add (η, slope and rate); the hinge-moment weight is the flap's, the modal
    weights the modes'.

    Parameters
    ----------
    flap : Flap
        The flap.
    modes : Modes
        The modal camber.
    """

    flap: Flap
    modes: Modes

    @property
    def n_modes(self) -> int:
        """The number of modes."""
        return self.modes.n_modes

    @property
    def breaks(self):
        """The flap's and the modes' breaks, sorted, without repeats."""
        return tuple(sorted(set(self.flap.breaks) | set(self.modes.breaks)))

    def shape(self, xc, body):
        """The sums of the flap's and the modes' η/c, ∂η/∂x and (∂η/∂t)/c."""
        a, b = self.flap.shape(xc, body), self.modes.shape(xc, body)
        return a[0] + b[0], a[1] + b[1], a[2] + b[2]

    def force_weight(self, xc):
        """The flap's hinge-moment weight."""
        return self.flap.force_weight(xc)

    def mode_weights(self, xc):
        """The modes' weights."""
        return self.modes.mode_weights(xc)

    def on_grid(self, xc_nodes, xc_q, xc_panel):
        """The sum of the flap's and the modes' grid functions."""
        f = Deformation.on_grid(self.flap, xc_nodes, xc_q, xc_panel)
        m = self.modes.on_grid(xc_nodes, xc_q, xc_panel)

        def deform(body):
            return tuple(a + b for a, b in zip(f(body), m(body)))

        return deform


def deformation_for(hinge: float | None, shapes: tuple = (), pivot: float = 0.25) -> Deformation:
    """The deformation of a configuration.

    Parameters
    ----------
    hinge : float or None
        Flap hinge x_b/c, or None without a flap.
    shapes : tuple of ModeShape, optional
        The mode shapes (empty: no modes).
    pivot : float, optional
        x_p/c.

    Returns
    -------
    Deformation
        :class:`Rigid`, :class:`Flap`, :class:`Modes` or :class:`FlapModes`.
    """
    if not shapes:
        return Flap(hinge) if hinge is not None else Rigid()
    modes = Modes(tuple(shapes), float(pivot))
    return modes if hinge is None else FlapModes(Flap(hinge), modes)

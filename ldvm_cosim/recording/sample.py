"""Make the sample recording ``recordings/sample.mcap`` (and optionally its Rerun replay).

``python -m ldvm_cosim.recording.sample [OUT.mcap] [--steps N] [--every K] [--rrd OUT.rrd]``

The case: a flat plate pitching about x_p = c/3 and heaving, with a flap at x_b = 0.75c, LEV shedding
on (LESP_crit = 0.11), dt = 0.015 c/U, for two periods of the motion

    h(t) = h0 sin ωt,  α(t) = α0 sin(ωt + π/2),  β(t) = β0 sin(ωt + π/2 + φ_β)

with h0 = 0.25c, α0 = 10°, β0 = 10°, φ_β = −π/2, ω = 2 U/c (reduced frequency k = ωc/2U = 1).
The same inputs give the same bytes.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

__all__ = ["sample_config", "harmonic_state", "make_sample"]

OMEGA = 2.0
H0 = 0.25
ALPHA0 = math.radians(10.0)
BETA0 = math.radians(10.0)
PHASE_ALPHA = math.pi / 2
PHASE_BETA = 0.0  # = pi/2 + phi_beta with phi_beta = -pi/2: the flap moves in phase with the heave


def sample_config():
    """The sample case's SolverConfig (flat plate, flap at 0.75c, pivot c/3, LESP_crit 0.11, dt = 0.015 c/U)."""
    from .. import SolverConfig

    return SolverConfig(pivot=1.0 / 3.0, hinge=0.75, lesp_crit=0.11, dt=0.015)


def harmonic_state(t: float, h0: float = H0, alpha0: float = ALPHA0, beta0: float = BETA0,
                   omega: float = OMEGA, phase_alpha: float = PHASE_ALPHA, phase_beta: float = PHASE_BETA):
    """BodyState of the harmonic heave / pitch / flap motion at time ``t`` (values and exact rates).

    h = h0 sin ωt, α = α0 sin(ωt + φ_α), β = β0 sin(ωt + φ), with the defaults of the module docstring.

    Parameters
    ----------
    t : float
        Time [c/U].
    h0 : float, optional
        Heave amplitude [c].
    alpha0, beta0 : float, optional
        Pitch and flap amplitudes [rad].
    omega : float, optional
        ω [rad per c/U].
    phase_alpha, phase_beta : float, optional
        φ_α and the flap's phase [rad] (π/2 + φ_β).

    Returns
    -------
    BodyState
        The state.
    """
    from .. import BodyState

    return BodyState(
        alpha=alpha0 * math.sin(omega * t + phase_alpha),
        alpha_dot=alpha0 * omega * math.cos(omega * t + phase_alpha),
        h=h0 * math.sin(omega * t),
        h_dot=h0 * omega * math.cos(omega * t),
        beta=beta0 * math.sin(omega * t + phase_beta),
        beta_dot=beta0 * omega * math.cos(omega * t + phase_beta),
    )


def make_sample(path, n_steps: int | None = None, snapshot_every: int = 10, case_file=None) -> Path:
    """Run the sample case for ``n_steps`` (default: two periods) and record it to ``path``.

    Recorded without wall-clock flushes, so the file is the same bytes on any machine.

    Parameters
    ----------
    path : str or Path
        The MCAP file.
    n_steps : int, optional
        Steps to run.
    snapshot_every : int, optional
        A wake snapshot every that many steps.
    case_file : optional
        Attached to the recording, as for :class:`~.writer.Recorder`.

    Returns
    -------
    Path
        ``path``.
    """
    from .. import AeroSolver
    from .writer import Recorder

    config = sample_config()
    if n_steps is None:
        n_steps = int(round(2 * (2 * math.pi / OMEGA) / config.dt))
    solver = AeroSolver(config)
    meta = {"case": "sample: heave + pitch + flap, k = 1", "h0": H0, "alpha0_deg": 10.0, "beta0_deg": 10.0,
            "omega": OMEGA}
    # flush_seconds=None: no wall-clock flush, so the file is the same bytes on any machine
    with Recorder(solver, path, snapshot_every=snapshot_every, case_file=case_file, metadata=meta,
                  flush_seconds=None) as rec:
        for i in range(1, n_steps + 1):
            rec.step(harmonic_state(i * config.dt), config.dt)
    return Path(path)


def main(argv: list[str] | None = None) -> int:
    """The command line (see the module docstring).

    Returns
    -------
    int
        0.
    """
    parser = argparse.ArgumentParser(prog="python -m ldvm_cosim.recording.sample", description=__doc__.split("\n")[0])
    parser.add_argument("out", nargs="?", default="recordings/sample.mcap")
    parser.add_argument("--steps", type=int, default=None, help="number of steps (default: two periods)")
    parser.add_argument("--every", type=int, default=10, help="wake snapshot every K steps")
    parser.add_argument("--rrd", default=None, help="also write the Rerun replay here")
    args = parser.parse_args(argv)
    path = make_sample(args.out, args.steps, args.every)
    print(f"wrote {path} ({path.stat().st_size} bytes)")
    if args.rrd:
        from .replay import replay

        replay(path, save=args.rrd)
        print(f"wrote {args.rrd}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

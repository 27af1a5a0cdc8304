"""The two-way section + plate against the one-way model, measured (docs/structure_plate.md quotes this
script's output): in-vacuo natural frequencies, energy conservation and the energy balance of a coupled
aerofoil run, and the growth rate of a released section near its flutter speed, for a typical section
carrying a plate clamped at the leading edge.

    PYTHONPATH=. python examples/section_plate_checks.py            # about 4 minutes (the flutter runs)
    PYTHONPATH=. python examples/section_plate_checks.py --quick    # without the flutter runs, seconds
"""

import argparse
import math
import time

import numpy as np
from scipy.linalg import eigh

from ldvm_cosim import AeroSolver, BodyState, SolverConfig
from ldvm_cosim.coupling import ExplicitStaggered, ImplicitIterative
from ldvm_cosim.flutter.linear import flutter_exact
from ldvm_cosim.flutter.time_domain import growth_rate
from ldvm_cosim.structure import SectionParameters, TypicalSection
from ldvm_cosim.structure.plate import FlexiblePlate, plate_mass_from_ratio
from ldvm_cosim.structure.section_plate import section_plate

# the section (its parameters include the plate's rigid-body inertia) and the plate: R = m/(ρc) = 3.93
# (μ_plate = 5, a quarter of the section's mass), S = EI/(ρU²c³) = 0.5, two cantilever modes
PARAMS = SectionParameters(mu=20.0, a=-0.5, x_alpha=0.1, r_alpha2=0.25, omega_h=0.5)
MODES = [{"kind": "beam", "n": k, "support": "clamped_le"} for k in (1, 2)]
PLATE_MASS, PLATE_EI = plate_mass_from_ratio(5.0), 0.5


def build(model, speed_index=4.0, dt=0.02, damping=0.0):
    cfg = SolverConfig(modes=() if model == "rigid" else MODES, dt=dt, n_nodes=40, n_fourier=20,
                       pivot=PARAMS.pivot_fraction)
    section = TypicalSection.for_aerofoil(PARAMS, cfg, speed_index)
    if model == "rigid":
        return cfg, section, section
    plate = FlexiblePlate.from_config(cfg, PLATE_MASS, PLATE_EI, damping=damping)
    return cfg, section, section_plate(section, plate, model=model)


def frequencies():
    _, section, two = build("two_way")
    plate = two.plate
    w_two = two.natural_frequencies()
    w_one = np.sort(np.concatenate([np.sqrt(eigh(section.stiffness_matrix, section.mass_matrix, eigvals_only=True)),
                                    plate.natural_frequencies()]))
    print(f"coupling integrals S (N x [h, alpha]): {np.round(two.coupling, 5).tolist()}")
    print("in vacuo, rad per c/U:  one-way (section | plate)   two-way   change   Newmark T/100 period error")
    w2, vecs = eigh(two.stiffness_matrix, two.mass_matrix)
    for i, (a, b) in enumerate(zip(w_one, w_two)):
        dt = 2 * math.pi / b / 100
        x0 = 1e-3 * vecs[:, i] / np.max(np.abs(vecs[:, i]))
        k = int(np.argmax(np.abs(x0)))
        two.reset(BodyState(h=x0[0], alpha=x0[1], q=tuple(x0[2:]), q_dot=(0.0, 0.0)))
        t, y = [0.0], [x0[k]]
        for _ in range(1000):
            two.step(np.zeros(4), dt)
            t.append(two.time)
            y.append(two.displacement[k])
        t, y = np.array(t), np.array(y)
        up = np.nonzero((y[:-1] < 0) & (y[1:] >= 0))[0]
        tc = t[up] - y[up] * (t[up + 1] - t[up]) / (y[up + 1] - y[up])
        err = np.mean(np.diff(tc)) * b / (2 * math.pi) - 1
        print(f"  mode {i + 1}:            {a:10.6f}              {b:10.6f}  {b / a - 1:+8.2%}   {err:.3e} "
              f"((w dt)^2/12 = {(2 * math.pi / 100) ** 2 / 12:.3e})")


def energy():
    _, _, two = build("two_way")
    two.reset(BodyState(h=0.02, alpha=-0.03, alpha_dot=0.01, q=(1e-3, -2e-4), q_dot=(0.0, 0.01)))
    e0, drift = two.energy(), 0.0
    for _ in range(2000):
        two.step(np.zeros(4), 0.05)
        drift = max(drift, abs(two.energy() - e0))
    print(f"in vacuo, 2000 steps of 0.05: max |E - E0| / E0 = {drift / e0:.1e}")
    runs = (("two_way", ImplicitIterative), ("two_way", ExplicitStaggered), ("one_way", ImplicitIterative))
    for model, master in runs:
        cfg, _, s = build(model, damping=0.02)
        t0 = time.perf_counter()
        master(AeroSolver(cfg), s, initial=BodyState(alpha=0.05, q=(0.0, 0.0), q_dot=(0.0, 0.0))).run(300, cfg.dt)
        eb = s.energy_balance() if model == "two_way" else s.plate.energy_balance()
        ref = max(abs(eb["work_aero"]), abs(eb["delta_energy"]), eb["dissipated"])
        what = "whole structure" if model == "two_way" else "plate only"
        print(f"released alpha0 = 0.05, U* = 4, 300 steps: {model} {master.name:8s} ({what}): W_aero "
              f"{eb['work_aero']:+.4e}  W_inertial {eb['work_inertial']:+.4e}  dE {eb['delta_energy']:+.4e}  "
              f"D {eb['dissipated']:.4e}  residual {eb['residual']:+.2e} = {eb['residual'] / ref:+.1e} of the "
              f"largest term ({time.perf_counter() - t0:.1f} s)")


def flutter(speeds=(2.9, 3.2), dt=0.05, n_steps=2000):
    lin = flutter_exact(PARAMS)
    print(f"rigid section, Theodorsen: U*_F = {lin.flutter_speed:.4f}, omega/omega_alpha = {lin.frequency_ratio:.4f}")
    print(f"released alpha0 = 0.01, implicit master, dt = {dt}, {n_steps} steps; growth rate sigma/omega_alpha "
          "(modal fit of h, alpha), frequency omega/omega_alpha")
    for model in ("rigid", "one_way", "two_way"):
        sig = []
        for u in speeds:
            cfg, section, s = build(model, u, dt)
            init = BodyState(alpha=0.01) if model == "rigid" else BodyState(alpha=0.01, q=(0.0, 0.0), q_dot=(0.0, 0.0))
            t0 = time.perf_counter()
            hist = ImplicitIterative(AeroSolver(cfg), s, initial=init).run(n_steps, dt)
            g = growth_rate(hist, section.omega_alpha, section.semichord)
            sig.append(g.sigma)
            print(f"  {model:8s} U* = {u:.3f}: sigma {g.sigma:+.5f}  omega {g.frequency:.4f}  (log decrement "
                  f"{g.log_decrement_sigma:+.5f}; {time.perf_counter() - t0:.0f} s)")
        (u0, u1), (s0, s1) = speeds, sig
        print(f"  {model:8s} U*_F (linear in sigma between the speeds) = {u0 - s0 * (u1 - u0) / (s1 - s0):.4f}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="skip the flutter runs")
    args = ap.parse_args()
    frequencies()
    energy()
    if not args.quick:
        flutter()


if __name__ == "__main__":
    main()

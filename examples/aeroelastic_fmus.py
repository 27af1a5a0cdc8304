"""The aerofoil and typical-section FMUs coupled three ways, and how well they agree.

Runs the case of ``interface/systems/aeroelastic.ssd`` (NACA-685-type section without its flap,
U* = 1.0, α(0) = 2°, dt = 0.05 c/U, 300 steps):

1. the Python objects (``AeroSolver`` + ``TypicalSection``) under the Python masters;
2. the two FMUs through fmpy under the same masters (``ldvm_cosim.coupling.fmu_components``);
3. the SSP file under libcosimpy (a Jacobi fixed-step master),

and prints the largest differences. Build the FMUs first: ``ldvm-cosim fmu build --model all``.

    NUMBA_NUM_THREADS=1 python examples/aeroelastic_fmus.py
"""

from __future__ import annotations

import numpy as np

from ldvm_cosim.coupling import ExplicitStaggered, ImplicitIterative
from ldvm_cosim.coupling.fmu_components import AeroFmu, SectionFmu
from ldvm_cosim.fmu.section import variables as sv
from ldvm_cosim.fmu.aero import variables as av
from ldvm_cosim.fmu.build import default_fmu_path, interface_dir
from ldvm_cosim.fmu.aero.parameters import solver_config
from ldvm_cosim.fmu.section.parameters import typical_section
from ldvm_cosim.fmu.ssp import component_parameters, fixed_step_experiment

SSD = interface_dir() / "systems" / "aeroelastic.ssd"


def full(table, given):
    values = {v.name: v.start for v in table if v.causality == "parameter"}
    values.update(given)
    return values


def largest(a, b) -> float:
    return float(np.max(np.abs(np.asarray(a) - np.asarray(b))))


def libcosim_run(n: int) -> np.ndarray:
    """Columns α [rad], h, Cl of the SSP system under libcosimpy, one row per step."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.WARNING)
    execution = CosimExecution.from_ssp_file(str(SSD))
    aero = execution.slave_index_from_instance_name("aero")
    section = execution.slave_index_from_instance_name("section")
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    rows = []
    for _ in range(n):
        execution.step()
        rows.append(observer.last_real_values(section, [sv.vr_of("alpha"), sv.vr_of("h")])
                    + observer.last_real_values(aero, [av.vr_of("Cl")]))
    return np.array(rows)


def main() -> None:
    from ldvm_cosim.aero.solver import AeroSolver

    params = component_parameters(SSD)
    aero_p, section_p = params["aero"], params["section"]
    _, stop, step = fixed_step_experiment(SSD)
    n = int(round(stop / step))

    def python_pair():
        return AeroSolver(solver_config(full(av.VARIABLES, aero_p))), typical_section(full(sv.VARIABLES, section_p))

    fmus = default_fmu_path("aero"), default_fmu_path("section")
    python = {s: ExplicitStaggered(*python_pair(), scheme=s).run(n, step) for s in ("gauss-seidel", "jacobi")}
    for scheme, want in python.items():
        with AeroFmu(fmus[0], aero_p) as a, SectionFmu(fmus[1], section_p) as s:
            got = ExplicitStaggered(a, s, scheme=scheme).run(n, step)
        print(f"fmpy vs Python, explicit {scheme:12s}  max|dalpha| = {largest(got.alpha, want.alpha):.3g} rad, "
              f"max|dCl| = {largest(got.cl, want.cl):.3g}")
    want = ImplicitIterative(*python_pair()).run(n, step)
    with AeroFmu(fmus[0], aero_p) as a, SectionFmu(fmus[1], dict(section_p, hold_loads=False)) as s:
        got = ImplicitIterative(a, s).run(n, step)
    print(f"fmpy vs Python, implicit               max|dalpha| = {largest(got.alpha, want.alpha):.3g} rad, "
          f"max|dCl| = {largest(got.cl, want.cl):.3g} (iterations per step {got.mean_iterations:.2f})")
    cosim = libcosim_run(n)
    for scheme, ref in python.items():
        print(f"libcosim vs Python, explicit {scheme:12s}  max|dalpha| = {largest(cosim[:, 0], ref.alpha):.3g} rad, "
              f"max|dCl| = {largest(cosim[:, 2], ref.cl):.3g}")
    print(f"pitch amplitude: {np.max(np.abs(cosim[: n // 4, 0])):.4g} rad in the first quarter, "
          f"{np.max(np.abs(cosim[-n // 4:, 0])):.4g} rad in the last")


if __name__ == "__main__":
    main()

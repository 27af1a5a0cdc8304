"""The LDVM against the linear thin-aerofoil theory of a harmonic camber deformation
(ldvm_cosim/theory/thin_aerofoil.py): prints the tables of docs/validation/deformation_theory.md.

Small amplitudes, LEVs off, N = 70, dt = 0.015, 4 cycles from rest; first harmonics and means of
the last cycle. Errors of complex amplitudes |Y − Y_ref| / |Y_ref|; of means |CT − CT_ref| / |CT_ref|.
The runs and the tables are ldvm_cosim.validation.deformation's, the same as the validation
report's section "Camber modes and flap against linear theory".

    PYTHONPATH=. python examples/deformation_linear_check.py [--quick]
"""

from __future__ import annotations

import argparse

from ldvm_cosim.validation.deformation import (K_MODES, K_PROPULSION, MODES, PROPULSION, mode_errors, modes_table,
                                               propulsion_case, propulsion_table)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="k = 1 only")
    args = ap.parse_args(argv)
    ks_modes = (1.0,) if args.quick else K_MODES
    ks_prop = (1.0,) if args.quick else K_PROPULSION
    print("Modes alone, q0 = 0.005: first-harmonic errors of the last of 4 cycles (%)")
    print("\n".join(modes_table([mode_errors(name, k) for name in MODES for k in ks_modes])))
    print()
    print("Heave h0 = 0.02c with a flap (hinge 0.75c, 2 deg, phase to the heave) or a mode (q0 = 0.01, "
          "90 deg ahead): mean CT and CP of the last of 4 cycles")
    print("\n".join(propulsion_table([propulsion_case(case, k) for case in PROPULSION for k in ks_prop])))


if __name__ == "__main__":
    main()

"""Peak gust loads of a typical section against the 1 − cos gradient length H: the LDVM through every
coupling path against the linear reference (docs/validation/gust_response.md).

    PYTHONPATH=. python examples/gust_envelope.py --fmu-dir /tmp/gust_fmus --json envelope.json \\
        --plot docs/validation/gust_envelope.png

The section is the NACA-685-type wing without its flap (flutter_sections.NACA685_2DOF) at U* = 1.2,
78 % of its linear flutter speed; w/U = 0.01, LEVs off, dt = 0.015 c/U. Paths: the explicit and the
implicit master over the Python solver and section, and (with ``--fmu-dir``, where the two FMUs are
built unless already there) the same masters over the aerofoil and section FMUs.
"""

import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from flutter_sections import NACA685_2DOF  # noqa: E402

import numpy as np  # noqa: E402

from ldvm_cosim.atmosphere.envelope import (envelope_table, gust_envelope, linear_envelope,  # noqa: E402
                                            parse_lengths, plot_envelope)

LENGTHS = (2.5, 5.0, 10.0, 25.0)
SPEED = 1.2


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--lengths", default=",".join(f"{h:g}" for h in LENGTHS), help="gradient lengths H [chords]")
    p.add_argument("--amplitude", type=float, default=0.01, help="w/U")
    p.add_argument("--dt", type=float, default=0.015, help="aerofoil step [c/U]")
    p.add_argument("--fmu-dir", help="also run the two FMUs (built into this folder unless there)")
    p.add_argument("--masters", default="explicit,implicit")
    p.add_argument("--json", help="write every path's result here")
    p.add_argument("--plot", help="the envelope figure (the first path; the linear line at 40 H)")
    args = p.parse_args()
    paths = [(m, None) for m in args.masters.split(",")]
    if args.fmu_dir:
        from ldvm_cosim.fmu.testing import built_fmu

        folder = Path(args.fmu_dir)
        fmus = tuple(next(iter(folder.glob(f"*/{name}")), None) or built_fmu(folder, model=model)
                     for name, model in (("LdvmAero.fmu", "aero"), ("LdvmSection.fmu", "section")))
        paths += [(m, fmus) for m in args.masters.split(",")]
    results = []
    for master, fmus in paths:
        result = gust_envelope(NACA685_2DOF, SPEED, args.lengths, amplitude=args.amplitude, dt=args.dt,
                               master=master, fmus=fmus, log=lambda line: print(line, file=sys.stderr, flush=True))
        results.append(result)
        print(envelope_table(result), flush=True)
        if args.json:
            Path(args.json).write_text(json.dumps(results, indent=2))
    if args.plot:
        lengths = parse_lengths(args.lengths)
        curve = linear_envelope(NACA685_2DOF, SPEED, np.geomspace(min(lengths), max(lengths), 40),
                                amplitude=args.amplitude)
        plot_envelope(results[0], args.plot, curve=curve, title=f"NACA-685-type section (2-DOF) at U* = {SPEED:g}, 1 - cos gust "
                                                   f"w/U = {args.amplitude:g}: peak response against H")


if __name__ == "__main__":
    main()

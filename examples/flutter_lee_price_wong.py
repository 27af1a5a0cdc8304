"""Lee-Price-Wong section: time-domain flutter speed with and without far-wake management.

The runs are long (10 flutter periods of 37.6 c/U each); far-wake merging (and removal) keeps the
vortex count and the cost down. This measures what it does to the flutter speed.

    NUMBA_NUM_THREADS=1 nice -n 10 python examples/flutter_lee_price_wong.py \
        --out docs/flutter/data/lee_price_wong.json
"""

import argparse
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from flutter_sections import LPW  # noqa: E402

from ldvm_cosim.aero.config import WakeManagement  # noqa: E402
from ldvm_cosim.flutter.time_domain import find_flutter_speed  # noqa: E402

VARIANTS = {
    "none": None,
    "merge20": WakeManagement(merge_beyond=20.0),
    "merge20_remove400": WakeManagement(merge_beyond=20.0, remove_beyond=400.0),
    "merge5_remove100": WakeManagement(merge_beyond=5.0, remove_beyond=100.0),
}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=list(VARIANTS))
    ap.add_argument("--master", default="explicit", choices=("explicit", "implicit"))
    ap.add_argument("--k-dt", type=float, default=0.02)
    ap.add_argument("--out", type=Path)
    args = ap.parse_args()
    results = {}
    for name in args.variants:
        t0 = time.perf_counter()
        r = find_flutter_speed(LPW, master=args.master, k_dt=args.k_dt, wake=VARIANTS[name], keep_histories=False,
                               log=lambda m, n=name: print(f"[{n}] {m}", flush=True))
        d = r.as_dict()
        d["wall_time_s"] = time.perf_counter() - t0
        d["wake"] = None if VARIANTS[name] is None else VARIANTS[name].__dict__
        results[name] = d
        print(f"[{name}] U*_F = {r.flutter_speed:.5f} ({100 * d['relative_difference']:+.2f} % vs exact "
              f"{r.linear.flutter_speed:.5f}), k = {r.reduced_frequency:.5f}, {d['wall_time_s']:.0f} s", flush=True)
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps(results, indent=1))


if __name__ == "__main__":
    main()

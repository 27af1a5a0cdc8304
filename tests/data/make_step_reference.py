"""Write tests/data/step_reference/<fingerprint>.npz: loads and final wakes of five short runs, the
reference that tests/test_substep.py holds the compiled sub-step to, bit for bit, on machines whose
numerics have that fingerprint (step_cases.numerics_fingerprint).

It is made with the numpy formulation of the sub-step (the commit before ldvm_cosim/substep.py was
added, which is where the compiled step came in), on the kind of machine it is for:

    git worktree add --detach /tmp/numpy-step "$(git log --format=%H --diff-filter=A -- ldvm_cosim/substep.py | tail -1)^"
    python tests/data/make_step_reference.py /tmp/numpy-step tests/data/step_reference
"""

import sys
from pathlib import Path

root, out = sys.argv[1], Path(sys.argv[2])
sys.path.insert(0, root)  # the code to run: the numpy formulation's checkout
sys.path.insert(1, str(Path(__file__).parent))  # step_cases

import numpy as np  # noqa: E402

import ldvm_cosim  # noqa: E402
from ldvm_cosim import AeroSolver  # noqa: E402
from step_cases import CASES, FIELDS, motion, numerics_fingerprint  # noqa: E402

assert ldvm_cosim.__file__.startswith(root), ldvm_cosim.__file__


arrays = {}
for name, (cfg, n, dt) in CASES.items():
    s = AeroSolver(cfg)
    rows = []
    for k in range(1, n + 1):
        loads = s.step(motion(k * dt), dt)
        rows.append([getattr(loads, f) for f in FIELDS] + [loads.n_tev, loads.n_lev])
    arrays[f"{name}/loads"] = np.array(rows, dtype=float)
    for f in ("x", "z", "gamma", "birth", "vx", "vz"):
        arrays[f"{name}/wake_{f}"] = getattr(s.wake, f)
    arrays[f"{name}/fourier"] = s.fourier
path = out / f"{numerics_fingerprint()}.npz"
np.savez_compressed(path, **arrays)
print(f"wrote {path}")

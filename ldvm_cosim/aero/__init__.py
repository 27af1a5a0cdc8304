"""The aerofoil solver: the LDVM discrete-vortex method with a trailing-edge flap.

One concern a module:

* :mod:`.solver` — :class:`~.solver.AeroSolver`: input checks, the state, the step contract;
* :mod:`.substep` — one sub-step's arithmetic, compiled: kinematics, Kelvin/LESP, shedding,
  loads, convection, far wake;
* :mod:`.config`, :mod:`.state`, :mod:`.statefile` — the configuration, the body state and the
  loads, the state as bytes;
* :mod:`.chord`, :mod:`.camber`, :mod:`.deformation`, :mod:`.kinematics` — the chord's
  discretisation, camber lines, time-varying camber (the flap), the body's motion;
* :mod:`.lesp`, :mod:`.loads` — the Kelvin/LESP solve, the loads;
* :mod:`.impulse` — the vortex-impulse force, a check of the loads that bypasses the pressure;
* :mod:`.gust` — the frozen vertical gust: the history of inputs at the leading edge that defines
  its field (``AeroSolver.step``'s ``gust``);
* :mod:`.wake`, :mod:`.penetration`, :mod:`.wake_management` — the free vortices, no vortex
  through the plate, the far wake's fade and merging;
* :mod:`.kernels`, :mod:`.summation`, :mod:`.fastsum`, :mod:`.jit` — vortex induction (compiled),
  numpy's pairwise sum in compiled code, the FMM for large wakes, numba and its cache.

The formulation is written out in ``docs/formulation.md``. Importing this package compiles
nothing; the first step does (numba caches the result, see :mod:`.jit`).
"""

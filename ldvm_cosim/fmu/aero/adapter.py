"""The FMU's behaviour, free of any FMI machinery: values, the solver's life cycle, steps and states.

``AeroAdapter`` is what the pythonfmu slave (``interface/ldvm_cosim_aero_slave.py``) delegates to; it
is plain Python so that it can be tested without building an FMU. It never raises from its public
methods: every failure is reported to ``emit(status, message)`` (status as FMI 2.0 numbers: 0 ok,
1 warning, 2 discard, 3 error), written to the ``last_error`` output, and turned into a return
value (``False`` for a failed step).

Notes
-----
Life cycle (FMI 2.0 co-simulation):

* instantiated / initialisation mode — inputs and parameters can be set;
* ``exit_initialisation()`` — the parameters become a :class:`SolverConfig`, the solver is created
  and reset to the body state given by the inputs at that moment (the state at the start time),
  and a recorder is opened if ``record_path`` is set. A bad parameter is logged there and makes
  every ``do_step`` fail with the same message (FMI 2.0 gives ``exitInitializationMode`` no way to
  fail from Python without destroying the instance, see ``interface/README.md``);
* ``do_step(t, h)`` — the inputs are the body state at t + h (the END of the step), with the
  first ``n_modes`` modal coordinates ``q_j`` and rates ``q_dot_j``, and the gust velocity
  (``gust_velocity``, the vertical gust reaching the leading edge, ``AeroSolver.step``'s ``gust``); the solver
  sub-steps if h > dt; the outputs become the loads at t + h. Outputs are zero until the first step
  (documented choice: no load has been computed yet; the solver starts from rest with no wake).
  A step the solver refuses (bad input, dt ≤ 0) or fails (any exception) leaves the solver exactly
  as it was (``AeroSolver.step`` contract 3), so the instance stays usable at once;
* ``get_state()`` / ``set_state()`` — an :class:`FmuState` with everything, for rollback;
* ``terminate()`` / ``close()`` — close the recording.
"""

from __future__ import annotations

import operator

from ...advice import lev_advice
from ...aero.state import BodyState
from ..adapter_base import DISCARD, ERROR, OK, STEPPING, TERMINATED, WARNING, AdapterBase
from ..adapter_base import describe as _describe
from ..fmustate import FmuState
from .parameters import recording_options, solver_config
from .variables import MAX_MODES, MODE_INPUTS, MODE_OUTPUTS, MODE_RATE_INPUTS, VARIABLES

__all__ = ["AeroAdapter", "OK", "WARNING", "DISCARD", "ERROR"]

_NAME_OF = tuple(v.name for v in VARIABLES)
_INPUT_SLICE = slice(0, 6)
_OUTPUTS = [(i, v.source) for i, v in enumerate(VARIABLES) if v.causality == "output" and v.source]
_OUT_FIRST, _OUT_LAST = _OUTPUTS[0][0], _OUTPUTS[-1][0]
assert [i for i, _ in _OUTPUTS] == list(range(_OUT_FIRST, _OUT_LAST + 1)), "load outputs must be contiguous"
_OUT_SLICE = slice(_OUT_FIRST, _OUT_LAST + 1)
_READ_LOADS = operator.attrgetter(*(s for _, s in _OUTPUTS))
_LAST_ERROR = _NAME_OF.index("last_error")
_GUST = _NAME_OF.index("gust_velocity")
assert _NAME_OF[:6] == ("alpha", "alpha_dot", "h", "h_dot", "beta", "beta_dot")


class AeroAdapter(AdapterBase):
    """One FMU instance's state and behaviour (see the module docstring).

    Typed get/set and reporting are :class:`AdapterBase`'s. The public methods never raise: a
    failure is reported to ``emit`` and turned into a return value.

    Parameters
    ----------
    emit : callable or None, optional
        ``emit(status, message)``, the FMI 2.0 logger (status 0 ok, 1 warning, 2 discard, 3 error).

    Attributes
    ----------
    values : list
        Every variable's current value, indexed by value reference (the slave's getters read it
        directly).
    solver : AeroSolver or None
        The solver (None before initialisation or when it failed).
    recorder : Recorder or None
        The recording, if ``record_path`` is set.
    broken : str or None
        Why the instance refuses every step after a step that advanced the solver but did not
        complete (None: not broken).
    """

    variables = VARIABLES

    def __init__(self, emit=None):
        """Set up an instance with no solver; ``emit`` as in the class docstring."""
        super().__init__(emit)
        self.solver = None
        self.recorder = None
        self.broken: str | None = None
        self._stepper = None
        self._n_modes = 0

    def body_state(self) -> BodyState:
        """The body state given by the inputs.

        Returns
        -------
        BodyState
            α [rad], α̇, h [length], ḣ, β [rad], β̇ from the inputs (forward speed ``u_ref``), with
            the modal coordinates and rates of the modes in use.
        """
        v = self.values
        n = self._modes_in_use()
        return BodyState(v[0], v[1], v[2], v[3], v[4], v[5], None, tuple(v[i] for i in MODE_INPUTS[:n]),
                         tuple(v[i] for i in MODE_RATE_INPUTS[:n]))

    def _modes_in_use(self) -> int:
        """How many mode slots the solver uses (before it exists: what the parameter says, bounded)."""
        if self.solver is not None:
            return self._n_modes
        try:
            return min(max(int(self.parameters()["n_modes"]), 0), MAX_MODES)
        except (TypeError, ValueError):
            return 0

    # ------------------------------------------------------------------ life cycle
    def exit_initialisation(self) -> bool:
        """Create the solver (and the recorder) at the end of initialisation.

        The solver is reset to the body state the inputs give at that moment (the state at the
        start time).

        Returns
        -------
        bool
            True on success; False, with the reason logged, if that fails (every ``do_step`` then
            fails with the same message).
        """
        self.phase = STEPPING
        self._close_recorder()
        self.solver = self._stepper = None
        self.config_error = None
        try:
            config = solver_config(self.parameters())
            recording = recording_options(self.parameters())
            from ...aero.solver import AeroSolver

            solver = AeroSolver(config)
            initial = self.body_state()
            try:
                solver.reset(initial)
            except ValueError as exc:
                raise ValueError(f"the inputs at initialisation (the body state at the start time): {exc}") from None
        except Exception as exc:
            self.config_error = f"not initialised: {_describe(exc)}"
            if isinstance(exc, ImportError):
                self.config_error += (" (the host's Python environment needs numpy, scipy and numba: "
                                      "see interface/README.md)")
            self._fail(ERROR, f"exitInitializationMode: {self.config_error}; every doStep will fail")
            return False
        self.solver = solver
        self._n_modes = solver.n_modes
        self._stepper = solver.step
        if recording.path:
            self._open_recorder(recording)
        return True

    def _open_recorder(self, recording) -> None:
        """Open the recording (a warning, and running without it, if that fails)."""
        try:
            try:
                from ...recording import Recorder
            except ImportError:
                from ...recording.writer import Recorder
            self.recorder = Recorder(self.solver, recording.path, snapshot_every=recording.snapshot_every)
        except Exception as exc:
            self.recorder = None
            self._fail(WARNING, f"record_path = {recording.path!r}: cannot record ({_describe(exc)}); "
                                f"running without recording")
            return
        self._stepper = self.recorder.step
        self._info(f"recording every step to {recording.path!r} (wake snapshot every "
                   f"{recording.snapshot_every} steps)")

    def _close_recorder(self) -> None:
        """Close the recording, if any (a warning if that fails); steps go to the solver again."""
        rec, self.recorder = self.recorder, None
        if rec is not None:
            if self.solver is not None:
                self._stepper = self.solver.step
            try:
                rec.close()
            except Exception as exc:
                self._fail(WARNING, f"closing the recording failed: {_describe(exc)}")

    def do_step(self, current_time: float, step_size: float) -> bool:
        """One communication step (see the module docstring).

        The inputs are the body state at ``current_time + step_size`` (the end of the step); the
        outputs become the loads there.

        Parameters
        ----------
        current_time : float
            t, the start of the step [time unit].
        step_size : float
            h [time unit]; the solver sub-steps if h > dt.

        Returns
        -------
        bool
            True on success. A refused or failed step returns False with the reason logged, and
            leaves the solver exactly as it was.
        """
        step = self._stepper
        if step is None or self.broken is not None:
            return self._refuse(current_time, step_size)
        if self._refuse_misplaced(current_time, step_size):
            return False
        values = self.values
        solver = self.solver
        count = solver.step_count
        n = self._n_modes
        try:
            if n:
                body = BodyState(values[0], values[1], values[2], values[3], values[4], values[5], None,
                                 tuple(values[i] for i in MODE_INPUTS[:n]),
                                 tuple(values[i] for i in MODE_RATE_INPUTS[:n]))
            else:
                body = BodyState(values[0], values[1], values[2], values[3], values[4], values[5])
            loads = step(body, step_size, values[_GUST])
        except Exception as exc:
            return self._step_failed(exc, current_time, step_size, count)
        values[_OUT_SLICE] = _READ_LOADS(loads)
        if n:
            for i, f in zip(MODE_OUTPUTS, loads.q_force):
                values[i] = f
        if values[_LAST_ERROR]:
            values[_LAST_ERROR] = ""
        self.time = current_time + step_size
        return True

    def _refusal(self) -> str:
        """Why a step is refused: the reason the instance is broken, else the base class's."""
        return self.broken if self.broken is not None else super()._refusal()

    def _step_failed(self, exc, current_time, step_size, count_before) -> bool:
        """Report a step that raised ``exc`` (a discard, or an error that breaks the instance if the
        solver advanced); returns False."""
        state = self.body_state()
        inputs = ", ".join(f"{n}={getattr(state, n)!r}" for n in _NAME_OF[:6])
        inputs += f", gust_velocity={self.values[_GUST]!r}"
        if state.q:
            inputs += f", q={state.q!r}, q_dot={state.q_dot!r}"
        where = f"doStep(t={current_time!r}, h={step_size!r}) failed"
        if self.solver.step_count != count_before:
            # the solver advanced but the step did not complete (the recorder failed after it)
            self.broken = (f"the last step advanced the solver but did not complete ({_describe(exc)}); "
                           f"restore an FMU state (fmi2SetFMUstate) or reset the instance")
            self._close_recorder()
            self._fail(ERROR, f"{where}: {self.broken}")
            return False
        kind = "input refused" if isinstance(exc, ValueError) else "solver failure"
        self._fail(DISCARD, f"{where}: {kind}: {_describe(exc)} [inputs: {inputs}]; the FMU state is "
                            f"unchanged (still at t={self.time!r}): change the input and retry, or roll back")
        return False

    def terminate(self) -> None:
        """End the simulation: close the recording; no step is accepted after it.

        When the wake holds LEVs, the advice on the run's settings (:mod:`ldvm_cosim.advice`) goes to
        the log first, one OK message per rule, as ``ldvm-cosim run`` prints it under its summary.
        """
        if self.solver is not None and self.solver.wake.n_lev:
            for a in lev_advice(self.solver.config, True):
                self._info(f"advice for LEV runs ({a.setting}): {a.message}")
        self._close_recorder()
        self._stepper = None
        self.phase = TERMINATED

    def close(self) -> None:
        """Release what the instance holds (the recording); safe to call more than once."""
        self._close_recorder()

    # ------------------------------------------------------------------ FMU state
    def get_state(self) -> FmuState:
        """Everything the instance holds, for rollback.

        Returns
        -------
        FmuState
            The values, phase, times, the solver's state (None without a solver), the
            configuration error and the broken reason.
        """
        blob = self.solver.get_state() if self.solver is not None else None
        return FmuState(tuple(self.values), self.phase, self.start_time, self.time, blob,
                        self.config_error, self.broken)

    def set_state(self, state) -> bool:
        """Restore a state.

        Parameters
        ----------
        state : FmuState
            A state from :meth:`get_state`, possibly of another instance.

        Returns
        -------
        bool
            True on success. On failure the instance is left as it was, and False is returned with
            the reason logged.
        """
        state = self._checked_state(state)
        if state is None:
            return False
        keep = {n: self.values[_NAME_OF.index(n)] for n in ("record_path", "snapshot_every")}
        try:
            solver = self.solver
            if state.solver_blob is not None:
                config = solver_config(self.parameters(state.values))
                if solver is None or solver.config != config:
                    from ...aero.solver import AeroSolver

                    solver = AeroSolver(config)
                solver.set_state(state.solver_blob)
        except Exception as exc:
            self._fail(ERROR, f"setFMUstate: the state cannot be restored ({_describe(exc)}); instance unchanged")
            return False
        if state.solver_blob is None or solver is not self.solver:
            if self.recorder is not None:
                self._fail(WARNING, "setFMUstate: the restored state has another configuration; "
                                    "the recording is closed")
            self._close_recorder()
        self.solver = solver if state.solver_blob is not None else None
        self._n_modes = self.solver.n_modes if self.solver is not None else 0
        if self.recorder is not None:
            self._stepper = self.recorder.step
        else:
            self._stepper = self.solver.step if self.solver is not None else None
        self.values[:] = list(state.values)
        for n, v in keep.items():
            self.values[_NAME_OF.index(n)] = v
        self.phase = state.phase
        self.start_time = state.start_time
        self.time = state.time
        self.config_error = state.config_error
        self.broken = state.broken
        return True

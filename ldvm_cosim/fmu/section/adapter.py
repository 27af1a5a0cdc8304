"""The typical-section FMU's behaviour, free of any FMI machinery (what ``LdvmSection`` delegates to).

:class:`SectionAdapter` is plain Python, tested without building an FMU, and follows the aerofoil
adapter's rules (:mod:`ldvm_cosim.fmu.aero.adapter`): it never raises from its public methods; a failure
is reported to ``emit(status, message)`` (0 ok, 1 warning, 2 discard, 3 error), written to the
``last_error`` output and returned as ``False``.

Life cycle (FMI 2.0 co-simulation):

* instantiated / initialisation mode — parameters and inputs can be set; the outputs show the
  initial state given by the parameters ``alpha0`` … ``beta_dot0`` (and its energy), so that a
  master propagating values during initialisation (libcosim) gives the aerofoil its initial state;
* ``exit_initialisation()`` — the parameters become a :class:`~ldvm_cosim.structure.TypicalSection`
  (:func:`ldvm_cosim.fmu.section.parameters.typical_section`) at the initial state with no force
  acting. A bad parameter is logged there and makes every ``do_step`` fail with the same message;
* ``do_step(t, h)`` — the inputs ``lift``, ``moment``, ``hinge_moment`` (dimensional, the
  aerofoil's) are the force at the **end** of the step, t + h. With ``hold_loads`` (default) they
  also replace the force acting at t, i.e. they are held over the step: exactly what
  :class:`~ldvm_cosim.coupling.ExplicitStaggered` does with the "last" predictor (``set_loads`` of the
  aerofoil's answer at t, then ``step`` with that answer as the prediction at t + h). Without it the
  force at t is the end force of the previous step (an iterating master sets a new end-of-step
  estimate each iteration and rolls back with the FMU state). The outputs become the motion at
  t + h. A refused step (non-finite load, h ≤ 0, Newton failure) leaves the section as it was;
* ``get_state()`` / ``set_state()`` — an :class:`~ldvm_cosim.fmu.fmustate.FmuState` whose blob is
  ``TypicalSection.get_state()``: restoring it makes the next step bitwise identical.
"""

from __future__ import annotations

from ..adapter_base import DISCARD, ERROR, INITIALISATION, INSTANTIATED, STEPPING, TERMINATED, AdapterBase
from ..adapter_base import describe as _describe
from ..fmustate import FmuState
from .parameters import hold_loads, typical_section
from .variables import MOTION_NAMES, VARIABLES, vr_of

__all__ = ["SectionAdapter", "STATE_MAGIC"]

STATE_MAGIC = b"LDVMSEC1"   # the 8-byte tag of this FMU's serialized states

_MOTION = slice(vr_of(MOTION_NAMES[0]), vr_of(MOTION_NAMES[-1]) + 1)
assert [vr_of(n) for n in MOTION_NAMES] == list(range(_MOTION.start, _MOTION.stop))
_LIFT, _MOMENT, _HINGE = vr_of("lift"), vr_of("moment"), vr_of("hinge_moment")
_ENERGY, _STEPS, _LAST_ERROR = vr_of("energy"), vr_of("section_steps"), vr_of("last_error")


class SectionAdapter(AdapterBase):
    """One section FMU instance's values and behaviour (see the module docstring).

    ``values`` is every variable's current value, indexed by value reference; typed get/set and
    reporting are :class:`AdapterBase`'s.

    Parameters
    ----------
    emit : callable, optional
        ``emit(status, message)`` (0 ok, 1 warning, 2 discard, 3 error).

    Attributes
    ----------
    section : TypicalSection or None
        The section, once initialised.
    hold : bool
        The ``hold_loads`` parameter: the input loads act over the whole step.
    """

    variables = VARIABLES
    state_kind = "ldvm-cosim section FMU state"

    def __init__(self, emit=None):
        super().__init__(emit)
        self.section = None
        self.hold = True
        self._built_from: dict | None = None     # the parameter values the section was built from
        self._preview_due = True

    def _before_get(self) -> None:
        """Before initialisation the outputs show the initial state the parameters give."""
        # before initialisation the outputs show the initial state the parameters give
        if self._preview_due and self.phase in (INSTANTIATED, INITIALISATION):
            self._preview()

    def _parameter_changed(self) -> None:
        """Show the new initial state at the next get."""
        self._preview_due = True

    def _write_outputs(self, section) -> None:
        """The motion, energy and step count of ``section`` into the outputs."""
        body = section.body_state()
        self.values[_MOTION] = [body.alpha, body.alpha_dot, body.h, body.h_dot, body.beta, body.beta_dot]
        self.values[_ENERGY] = section.energy()
        self.values[_STEPS] = section.step_count

    def _preview(self) -> None:
        """Outputs before initialisation ends: the initial state the parameters give."""
        self._preview_due = False
        try:
            self._write_outputs(typical_section(self.parameters()))
        except Exception:   # reported at exitInitializationMode; show what the parameters say
            v = self.values
            v[_MOTION] = [float(v[vr_of(f"{n}0")]) for n in MOTION_NAMES]
            v[_ENERGY] = 0.0

    # ------------------------------------------------------------------ life cycle
    def exit_initialisation(self) -> bool:
        """Build the section; False, with the reason logged, if the parameters are bad.

        A bad parameter then makes every ``do_step`` fail with the same message.

        Returns
        -------
        bool
            True when the section was built.
        """
        self.phase = STEPPING
        self.section, self.config_error = None, None
        params = self.parameters()
        try:
            section = typical_section(params)
            hold = hold_loads(params)
        except Exception as exc:
            self.config_error = f"not initialised: {_describe(exc)}"
            if isinstance(exc, ImportError):
                self.config_error += " (the host's Python environment needs numpy: see interface/README.md)"
            self._fail(ERROR, f"exitInitializationMode: {self.config_error}; every doStep will fail")
            return False
        self.section, self.hold, self._built_from = section, hold, params
        self._write_outputs(section)
        return True

    def do_step(self, current_time: float, step_size: float) -> bool:
        """One communication step; True on success (see the module docstring).

        Parameters
        ----------
        current_time : float
            t, where the instance must be [s].
        step_size : float
            h [s].

        Returns
        -------
        bool
            False on a refused step (not initialised, misplaced, non-finite load, h ≤ 0, Newton failure),
            which leaves the section as it was, with the reason logged and in ``last_error``.
        """
        section = self.section
        if section is None or self.phase != STEPPING:
            return self._refuse(current_time, step_size)
        if self._refuse_misplaced(current_time, step_size):
            return False
        v = self.values
        q = [v[_LIFT], v[_MOMENT], v[_HINGE]][: section.ndof]
        before = section.force
        try:
            if self.hold:
                section.set_loads(q)
            section.step(q, step_size)
        except Exception as exc:
            section.set_loads(before)    # step() changed nothing; undo set_loads
            inputs = ", ".join(f"{n}={v[vr_of(n)]!r}" for n in ("lift", "moment", "hinge_moment"))
            kind = "input refused" if isinstance(exc, ValueError) else "section failure"
            self._fail(DISCARD, f"doStep(t={current_time!r}, h={step_size!r}) failed: {kind}: {_describe(exc)} "
                                f"[inputs: {inputs}]; the FMU state is unchanged (still at t={self.time!r}): "
                                f"change the input and retry, or roll back")
            return False
        self._write_outputs(section)
        if v[_LAST_ERROR]:
            v[_LAST_ERROR] = ""
        self.time = current_time + step_size
        return True

    def terminate(self) -> None:
        """Enter the terminated phase."""
        self.phase = TERMINATED

    def close(self) -> None:
        """Nothing to release (no files); kept for symmetry with the aerofoil adapter."""

    # ------------------------------------------------------------------ FMU state
    def get_state(self) -> FmuState:
        """The FMU state: the values, phase, times and ``TypicalSection.get_state()``.

        The solver blob is None before initialisation.
        """
        blob = self.section.get_state() if self.section is not None else None
        return FmuState(tuple(self.values), self.phase, self.start_time, self.time, blob, self.config_error)

    def set_state(self, state) -> bool:
        """Restore ``state``.

        It may have been made by an instance with other parameters: the section is then rebuilt from the
        state's.

        Parameters
        ----------
        state : FmuState
            The state to restore.

        Returns
        -------
        bool
            False on failure; the instance is then unchanged.
        """
        state = self._checked_state(state)
        if state is None:
            return False
        section, hold, built_from = self.section, self.hold, self._built_from
        try:
            if state.solver_blob is not None:
                params = self.parameters(state.values)
                if section is None or params != built_from:
                    section, hold, built_from = typical_section(params), hold_loads(params), params
                section.set_state(state.solver_blob)
            else:
                section, built_from = None, None
        except Exception as exc:
            self._fail(ERROR, f"setFMUstate: the state cannot be restored ({_describe(exc)}); instance unchanged")
            return False
        self.section, self.hold, self._built_from = section, hold, built_from
        self.values[:] = list(state.values)
        self.phase, self.start_time, self.time = state.phase, state.start_time, state.time
        self.config_error = state.config_error
        self._preview_due = False
        return True

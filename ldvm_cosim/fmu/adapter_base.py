"""What every FMU adapter shares: the value list, typed get/set by value reference, and reporting.

An adapter (:class:`~ldvm_cosim.fmu.aero.adapter.AeroAdapter`,
:class:`~ldvm_cosim.fmu.section.adapter.SectionAdapter`) is one FMU instance's values and behaviour,
free of any FMI machinery. Its class names its variable table (``variables``: value reference =
index; each row has ``name``, ``type``, ``causality``, ``start``); this base keeps ``values`` (every
variable's current value, indexed by value reference, read directly by the slave's getters) and
enforces the FMI rules for setting them:

* inputs can be set at any time;
* parameters until the end of initialisation mode (later: an error in the log, the value ignored);
* outputs never; a reference of the wrong type or unknown: an error in the log, a neutral value
  (NaN, 0, false, '') for a get.

Nothing here raises: failures go to ``emit(status, message)`` (0 ok, 1 warning, 2 discard,
3 error) and to the ``last_error`` output.

The base also holds the life-cycle pieces both FMUs share: the experiment's start time, the time
the instance is at, why a configuration failed (``config_error``), the refusal of a ``doStep`` that
cannot run or does not start where the instance is, and the check of a state handed to
``set_state``.
"""

from __future__ import annotations

import math

from .. import __version__
from .fmustate import FmuState, InvalidState

__all__ = ["AdapterBase", "describe", "OK", "WARNING", "DISCARD", "ERROR",
           "INSTANTIATED", "INITIALISATION", "STEPPING", "TERMINATED"]

OK, WARNING, DISCARD, ERROR = 0, 1, 2, 3
INSTANTIATED, INITIALISATION, STEPPING, TERMINATED = "instantiated", "initialisation", "stepping", "terminated"

_CONVERT = {"Real": float, "Integer": int, "Boolean": bool, "String": str}
_NEUTRAL = {"Real": math.nan, "Integer": 0, "Boolean": False, "String": ""}


def describe(exc: BaseException) -> str:
    """``Type: message`` of an exception, for the log (the type alone when it has no message).

    Parameters
    ----------
    exc : BaseException
        The exception.

    Returns
    -------
    str
        The text.
    """
    text = str(exc)
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


def _time_tolerance(t: float) -> float:
    """The tolerance on a ``doStep``'s start time at time ``t``: 1e-9 max(1, |t|)."""
    return 1e-9 * max(1.0, abs(t))


class AdapterBase:
    """Values, typed access and reporting of one FMU instance (see the module docstring).

    Subclasses set ``variables`` (and ``state_kind``, what their FMU states are called in the log)
    and may override three hooks: :meth:`_before_get` (called before values are read),
    :meth:`_parameter_changed` (after a parameter was set) and :meth:`_refusal` (why a ``doStep``
    cannot run).

    Parameters
    ----------
    emit : callable, optional
        ``emit(status, message)`` with status 0 ok, 1 warning, 2 discard, 3 error; default: discard
        the messages.

    Attributes
    ----------
    values : list
        Every variable's current value, indexed by value reference.
    phase : str
        :data:`INSTANTIATED`, :data:`INITIALISATION`, :data:`STEPPING` or :data:`TERMINATED`.
    start_time : float
        The experiment's start time.
    time : float
        The time the instance is at.
    config_error : str or None
        Why a configuration failed.
    """

    variables: tuple = ()
    state_kind = "ldvm-cosim FMU state"

    def __init_subclass__(cls, **kwargs):
        """Index the subclass's variable table.

        Names, references per type, inputs, parameters and ``last_error``.
        """
        super().__init_subclass__(**kwargs)
        rows = cls.variables
        cls._names = tuple(v.name for v in rows)
        cls._by_type = {t: frozenset(i for i, v in enumerate(rows) if v.type == t) for t in _CONVERT}
        cls._inputs = frozenset(i for i, v in enumerate(rows) if v.causality == "input")
        cls._parameters = frozenset(i for i, v in enumerate(rows) if v.causality == "parameter")
        cls._last_error = cls._names.index("last_error") if "last_error" in cls._names else None

    def __init__(self, emit=None):
        self.values = [v.start for v in self.variables]
        self.phase = INSTANTIATED
        self.start_time = 0.0
        self.time = 0.0
        self.config_error: str | None = None
        self._emit = emit if emit is not None else (lambda status, message: None)

    def parameters(self, values=None) -> dict:
        """``{name: value}`` of the parameters, from ``values`` (default: the current values).

        Parameters
        ----------
        values : list, optional
            Values indexed by value reference.

        Returns
        -------
        dict
            The parameters by name, in value-reference order.
        """
        values = self.values if values is None else values
        return {self._names[i]: values[i] for i in sorted(self._parameters)}

    @staticmethod
    def package_version() -> str:
        """The version of ldvm-cosim."""
        return __version__

    # ------------------------------------------------------------------ life cycle
    def setup_experiment(self, start_time: float) -> bool:
        """Take ``start_time`` as the experiment's start (and the time the instance is at).

        A start time that is not a finite number is refused at once, with an error naming
        ``startTime`` (the FMU's status gate turns it into fmi2Error), and the instance keeps its
        previous start time: accepting it would leave the instance at a time no ``doStep`` can
        start from.

        Parameters
        ----------
        start_time : float
            The start time [time unit].

        Returns
        -------
        bool
            False on refusal.
        """
        try:
            t = float(start_time)
        except (TypeError, ValueError):
            t = math.nan
        if not math.isfinite(t):
            self._fail(ERROR, f"setupExperiment: startTime = {start_time!r}: must be a finite number; refused "
                              f"(the start time stays {self.start_time!r})")
            return False
        self.start_time = self.time = t
        return True

    def enter_initialisation(self) -> None:
        """Enter initialisation mode."""
        self.phase = INITIALISATION

    def _refusal(self) -> str:
        """Why a ``doStep`` cannot run now."""
        if self.phase == TERMINATED:
            return "the instance is terminated"
        if self.config_error is not None:
            return self.config_error
        return "the instance is not initialised (call exitInitializationMode first)"

    def _refuse(self, current_time, step_size) -> bool:
        """Log the refusal of a ``doStep`` (discard) with :meth:`_refusal`'s reason; returns False."""
        self._fail(DISCARD, f"doStep(t={current_time!r}, h={step_size!r}) refused: {self._refusal()}")
        return False

    def _refuse_misplaced(self, current_time, step_size) -> bool:
        """True, with the refusal logged, if a ``doStep`` does not start where the instance is."""
        if abs(current_time - self.time) <= _time_tolerance(self.time):
            return False
        self._fail(DISCARD, f"doStep(t={current_time!r}, h={step_size!r}) refused: the instance is at "
                            f"t={self.time!r}; call doStep from there, or restore an FMU state first")
        return True

    def _checked_state(self, state) -> FmuState | None:
        """``state`` if it is one of this package's FMU states, else None with the reason logged."""
        if isinstance(state, InvalidState):
            self._fail(ERROR, f"setFMUstate: {state.reason}")
            return None
        if not isinstance(state, FmuState):
            self._fail(ERROR, f"setFMUstate: not an {self.state_kind} ({type(state).__name__})")
            return None
        return state

    # ------------------------------------------------------------------ reporting
    def _fail(self, status: int, message: str) -> None:
        """Report ``message`` with ``status``, and put it in the ``last_error`` output.

        A broken logger is ignored: it must not break the FMU.
        """
        if self._last_error is not None:
            self.values[self._last_error] = message
        try:
            self._emit(status, message)
        except Exception:  # a broken logger must not break the FMU
            pass

    def _info(self, message: str) -> None:
        """Report ``message`` as OK (a broken logger is ignored)."""
        try:
            self._emit(OK, message)
        except Exception:
            pass

    # ------------------------------------------------------------------ hooks
    def _before_get(self) -> None:
        """Called before any value is read (e.g. to show the initial state of new parameters)."""

    def _parameter_changed(self) -> None:
        """Called after a parameter was set (during instantiation or initialisation)."""

    # ------------------------------------------------------------------ getters and setters
    def get(self, type_name: str, vrs) -> list:
        """Values of ``vrs`` (all of type ``type_name``).

        Parameters
        ----------
        type_name : str
            "Real", "Integer", "Boolean" or "String".
        vrs : iterable of int
            Value references.

        Returns
        -------
        list
            The values; a wrong or unknown reference gives a neutral value (NaN, 0, false, '') and an error
            in the log.
        """
        self._before_get()
        values, valid = self.values, self._by_type[type_name]
        try:
            if valid.issuperset(vrs):  # the hot path
                return [values[vr] for vr in vrs]
        except TypeError:
            pass
        out = []
        for vr in vrs:
            if vr in valid:
                out.append(values[vr])
            else:
                self._fail(ERROR, f"get{type_name}: value reference {vr!r} is not a {type_name} variable")
                out.append(_NEUTRAL[type_name])
        return out

    def set(self, type_name: str, vrs, new_values) -> None:
        """Set ``vrs`` to ``new_values`` under the rules of the module docstring.

        Inputs can be set at any time, parameters until the end of initialisation mode, outputs never; a
        refused value is ignored, with an error in the log (nothing raises).

        Parameters
        ----------
        type_name : str
            "Real", "Integer", "Boolean" or "String".
        vrs : iterable of int
            Value references.
        new_values : iterable
            The values, converted to the type.
        """
        values = self.values
        vrs = list(vrs)
        new_values = list(new_values)
        if type_name == "Real" and self._inputs.issuperset(vrs):  # the hot path: the inputs each step
            for vr, x in zip(vrs, new_values):
                values[vr] = float(x)
            return
        valid, convert = self._by_type[type_name], _CONVERT[type_name]
        for vr, x in zip(vrs, new_values):
            if vr not in valid:
                self._fail(ERROR, f"set{type_name}: value reference {vr!r} is not a {type_name} variable; ignored")
            elif vr in self._inputs:
                values[vr] = convert(x)
            elif vr in self._parameters:
                if self.phase in (INSTANTIATED, INITIALISATION):
                    values[vr] = convert(x)
                    self._parameter_changed()
                else:
                    self._fail(ERROR, f"set{type_name}: parameter {self._names[vr]} is fixed after initialisation; "
                                      f"the value {x!r} is ignored (it stays {values[vr]!r})")
            else:
                self._fail(ERROR, f"set{type_name}: {self._names[vr]} is an output and cannot be set; ignored")

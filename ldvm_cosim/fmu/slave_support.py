"""What the pythonfmu slaves (FMI 2.0 and FMI 3.0) share: guarded methods, a logger, sys.path care.

The slaves in ``interface/`` delegate everything to :class:`ldvm_cosim.fmu.aero.adapter.AeroAdapter`;
this module holds the few FMI-side helpers that both need:

* :func:`guard` — a method decorator: any exception is logged through the adapter and turned into
  a neutral return value (an exception reaching pythonfmu makes the instance unusable and the host
  crash later);
* :func:`make_emit` — a logger into pythonfmu's message queue that holds no reference to the slave
  (so a freed instance is released at once) and, for FMI 2.0, escapes ``%`` (FMI 2.0 loggers treat
  the message as a printf format);
* :func:`neutral` — the value a getter returns for a reference it cannot serve;
* :func:`tidy_sys_path` — pythonfmu inserts the resources folder into ``sys.path`` once per
  instance; keep one occurrence;
* :class:`AdapterForwarding` — the methods whose FMI names are the same in pythonfmu (FMI 2.0) and
  pythonfmu3 (FMI 3.0), forwarded to the adapter: the life cycle after instantiation, the Boolean and
  String values, and the FMU state. A slave class lists it before its binding's base class and adds
  what differs: the variables' registration and the Real/Integer (Float64/Int32) accessors.
"""

from __future__ import annotations

import sys

from . import fmustate

__all__ = ["guard", "make_emit", "neutral", "tidy_sys_path", "discard", "AdapterForwarding"]

_CATEGORY = {0: "logAll", 1: "logStatusWarning", 2: "logStatusDiscard", 3: "logStatusError"}


def make_emit(queue: list, make_message, statuses: dict, printf_escape: bool = True):
    """``emit(status, text)`` appending ``make_message(fmi_status, category, text)`` to ``queue``.

    Parameters
    ----------
    queue : list
        pythonfmu's message queue (the logger holds no reference to the slave).
    make_message : callable
        The binding's message constructor.
    statuses : dict
        Maps the adapter's 0…3 to the binding's status enum (3 for an unknown status).
    printf_escape : bool, optional
        FMI 2.0 loggers format the message like printf (escape ``%``); FMI 3.0 ones take it as it is.

    Returns
    -------
    callable
        ``emit(status, message)``.
    """
    fallback = statuses[3]

    def emit(status, message):
        """Queue ``message`` with the binding's status and the log category of ``status``."""
        text = str(message)
        if printf_escape:
            text = text.replace("%", "%%")
        queue.append(make_message(statuses.get(status, fallback), _CATEGORY.get(status, "logAll"), text))

    return emit


def discard(status, message) -> None:
    """A logger that drops everything (used while an instance is being destroyed)."""


def guard(method_name: str, default=None):
    """Decorate a slave method: on any exception, log it and return ``default``.

    Parameters
    ----------
    method_name : str
        The FMI name, for the log.
    default : object or callable, optional
        The return value on an exception; called with the method's arguments when callable.

    Returns
    -------
    callable
        The decorator.
    """

    def decorate(fn):
        """The guarded ``fn`` (same name and docstring)."""
        def wrapper(self, *args):
            """``fn(self, *args)``; on any exception, an error in the adapter's log and ``default``."""
            try:
                return fn(self, *args)
            except BaseException as exc:  # noqa: BLE001 - nothing may reach the host
                try:
                    self._adapter._fail(3, f"{method_name}: internal error: {type(exc).__name__}: {exc}")
                except BaseException:
                    pass
                try:
                    return default(*args) if callable(default) else default
                except BaseException:
                    return None

        wrapper.__name__ = fn.__name__
        wrapper.__doc__ = fn.__doc__
        return wrapper

    return decorate


def neutral(type_name: str):
    """Getter fallback: NaN, 0, false or '' for each requested reference.

    Parameters
    ----------
    type_name : str
        "Real", "Integer", "Boolean" or "String".

    Returns
    -------
    callable
        ``vrs ↦ [value] * len(vrs)``.
    """
    value = {"Real": float("nan"), "Integer": 0, "Boolean": False, "String": ""}[type_name]
    return lambda vrs: [value] * len(vrs)


def tidy_sys_path(resources) -> None:
    """Keep one occurrence (the first) of ``resources`` in ``sys.path``, so that it stays bounded."""
    try:
        if resources and sys.path.count(resources) > 1:
            first = sys.path.index(resources)
            sys.path[:] = [p for i, p in enumerate(sys.path) if p != resources or i == first]
    except BaseException:
        pass


class AdapterForwarding:
    """The slave methods that FMI 2.0 and FMI 3.0 (pythonfmu and pythonfmu3) name alike, forwarded.

    Forwarded to ``self._adapter`` (:class:`~ldvm_cosim.fmu.adapter_base.AdapterBase`) under :func:`guard`.

    Attributes
    ----------
    variables : tuple
        The variable table; value reference = index.
    state_magic : bytes
        The 8-byte tag of the serialized states, used by the state (de)serialization.
    """

    variables: tuple = ()
    state_magic: bytes = fmustate.MAGIC

    # -- life cycle --------------------------------------------------------------------------------
    @guard("enterInitializationMode")
    def enter_initialization_mode(self):
        """Enter initialisation mode."""
        self._adapter.enter_initialisation()

    @guard("exitInitializationMode")
    def exit_initialization_mode(self):
        """Leave initialisation mode (the adapter configures the instance)."""
        self._adapter.exit_initialisation()

    @guard("doStep", default=False)
    def do_step(self, current_time, step_size):
        """The adapter's ``do_step``; False on an exception."""
        return self._adapter.do_step(current_time, step_size)

    @guard("terminate")
    def terminate(self):
        """Terminate the instance."""
        self._adapter.terminate()

    def __del__(self):
        """Release what the adapter holds for an instance freed without terminate, logging nothing."""
        # release what the adapter holds (the aerofoil's recording) for an instance freed without
        # terminate, logging nothing (the queue is not flushed any more at this point)
        try:
            self._adapter._emit = discard
            self._adapter.close()
        except BaseException:
            pass

    # -- Boolean and String values -----------------------------------------------------------------
    @guard("getBoolean", default=neutral("Boolean"))
    def get_boolean(self, vrs):
        """The Boolean values of ``vrs``."""
        return self._adapter.get("Boolean", vrs)

    @guard("getString", default=neutral("String"))
    def get_string(self, vrs):
        """The String values of ``vrs``."""
        return self._adapter.get("String", vrs)

    @guard("setBoolean")
    def set_boolean(self, vrs, values):
        """Set Boolean values."""
        self._adapter.set("Boolean", vrs, values)

    @guard("setString")
    def set_string(self, vrs, values):
        """Set String values."""
        self._adapter.set("String", vrs, values)

    # -- FMU state ---------------------------------------------------------------------------------
    @guard("getFMUstate", default=lambda: fmustate.InvalidState("getFMUstate failed"))
    def _get_fmu_state(self):
        """The adapter's FMU state (an :class:`~.fmustate.InvalidState` on an exception)."""
        return self._adapter.get_state()

    @guard("setFMUstate")
    def _set_fmu_state(self, state):
        """Restore an FMU state in the adapter."""
        self._adapter.set_state(state)

    @classmethod
    def _fmu_state_to_bytes(cls, state):
        """The byte form of ``state``; ``b""`` for an invalid state or on any exception."""
        try:
            if isinstance(state, fmustate.InvalidState):
                return b""
            from .. import __version__

            return fmustate.to_bytes(state, __version__, variables=cls.variables, magic=cls.state_magic)
        except BaseException:
            return b""

    @classmethod
    def _fmu_state_from_bytes(cls, data):
        """The state of ``data``; an :class:`~.fmustate.InvalidState` saying why when it cannot be read."""
        try:
            return fmustate.from_bytes(data, variables=cls.variables, magic=cls.state_magic)
        except BaseException as exc:
            return fmustate.InvalidState(f"deSerializeFMUstate: {exc}")

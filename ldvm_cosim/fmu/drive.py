"""Helpers to drive ``LdvmAero.fmu`` from Python with fmpy: input tables and a logging slave.

**Which input does the FMU see?** ``fmpy.simulate_fmu`` sets the inputs interpolated at the START
of each communication step (``input.apply(t)`` before ``doStep(t, h)``), while the FMU reads them as
the body state at the END of the step (t + h). A plain table of the motion therefore lags the
motion by one communication step. :func:`end_of_step_inputs` builds the table so that the FMU sees
the state at t + h in ``doStep(t, h)`` and the state at the start time during initialisation
(which ``exitInitializationMode`` takes as the body state at the start time): a duplicated time
stamp at the start time is an input event, before which fmpy applies the initial state and after
which the first end-of-step state.

:class:`SlaveSession` wraps ``fmpy.fmi2.FMU2Slave`` with a logger that keeps every FMU message,
by variable name instead of value reference; it is what the tests and benchmarks use.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .aero.variables import INPUT_NAMES, MODE_INPUT_NAMES

__all__ = ["end_of_step_inputs", "start_of_step_inputs", "SlaveSession", "communication_times"]


def communication_times(start: float, step: float, n: int) -> np.ndarray:
    """The communication points fmpy's ``simulate_fmu`` uses: ``start + k·step``, k = 0…n.

    The same floating-point operations, so the values are identical.

    Parameters
    ----------
    start : float
        The start time.
    step : float
        The communication step.
    n : int
        The number of steps.

    Returns
    -------
    ndarray, shape (n + 1,)
        The points.
    """
    return start + np.arange(n + 1) * step


def _table(times, rows_time, columns):
    """An empty input table: a ``time`` column at ``rows_time`` and one per input in ``columns``.

    ``ValueError`` on a name that is not an input of the FMU.
    """
    names = [n for n in columns]
    unknown = [n for n in names if n not in INPUT_NAMES + MODE_INPUT_NAMES]
    if unknown:
        raise ValueError(f"not inputs of the FMU: {unknown} (inputs are {list(INPUT_NAMES + MODE_INPUT_NAMES)})")
    table = np.zeros(len(rows_time), dtype=[("time", np.float64)] + [(n, np.float64) for n in names])
    table["time"] = rows_time
    return table, names


def end_of_step_inputs(times, **signals) -> np.ndarray:
    """Input table for ``fmpy.simulate_fmu`` such that ``doStep(t_k, h)`` sees the signals at t_{k+1}.

    During initialisation the FMU sees the values at t_0 (see the module docstring: a duplicated time
    stamp at the start time is an input event).

    Parameters
    ----------
    times : array_like
        The communication points t_0…t_N (use :func:`communication_times`), at least two, strictly
        increasing.
    **signals : array_like
        Each an array of its values at those points (``alpha=…, alpha_dot=…``); missing inputs stay at
        their start value 0.

    Returns
    -------
    ndarray
        A structured array with ``time`` and one field per signal.

    Raises
    ------
    ValueError
        On bad ``times``, a signal of the wrong length, or a name that is not an input of the FMU.
    """
    t = np.asarray(times, dtype=np.float64)
    if t.ndim != 1 or t.size < 2 or np.any(np.diff(t) <= 0):
        raise ValueError("times: give at least two strictly increasing communication points")
    gap = t[1] - t[0]
    # rows: (t0 - gap, s0), (t0, s0), (t0, s1), (t1, s2), ..., (t_{N-1}, s_N), (t_N, s_N)
    rows_time = np.concatenate([[t[0] - gap, t[0]], t[:-1], [t[-1]]])
    table, names = _table(t, rows_time, signals)
    for n in names:
        s = np.asarray(signals[n], dtype=np.float64)
        if s.shape != t.shape:
            raise ValueError(f"{n}: {s.shape[0] if s.ndim else 0} values for {t.size} communication points")
        table[n] = np.concatenate([[s[0], s[0]], s[1:], [s[-1]]])
    return table


def start_of_step_inputs(times, **signals) -> np.ndarray:
    """The plain table (what fmpy expects by default): ``doStep(t_k, h)`` sees the values at t_k.

    Parameters
    ----------
    times : array_like
        The communication points.
    **signals : array_like
        Each an array of its values at those points.

    Returns
    -------
    ndarray
        A structured array with ``time`` and one field per signal.

    Raises
    ------
    ValueError
        On a name that is not an input of the FMU.
    """
    t = np.asarray(times, dtype=np.float64)
    table, names = _table(t, t, signals)
    for n in names:
        table[n] = np.asarray(signals[n], dtype=np.float64)
    return table


class SlaveSession:
    """One FMU instance driven step by step through fmpy, with its log messages kept.

    ::

        with SlaveSession("LdvmAero.fmu", parameters={"hinge": 0.75}) as s:
            s.initialise(start_time=0.0, alpha=0.0)
            s.set(alpha=0.01)
            ok = s.step(0.015)              # False on a failed step (fmi2Discard)
            cl, cm = s.get("Cl", "Cm")
            s.messages                      # [(status, category, text), ...]

    Variables are looked up by name in the FMU's modelDescription, so any FMU works (``LdvmAero``,
    ``LdvmSection``, ...).

    Parameters
    ----------
    fmu : str or Path
        The FMU file.
    unzip_dir : str or Path, optional
        Reuses an extracted FMU (fast when instantiating many times); otherwise the FMU is extracted to
        a temporary folder that is removed on :meth:`close`.
    instance_name : str, optional
        The instance name.
    parameters : dict, optional
        Variables set by name right after instantiation.
    logging_on : bool, optional
        Instantiate with logging on.
    model_description : optional
        fmpy's model description, if already read.

    Attributes
    ----------
    messages : list of tuple
        (status, category, text) of every FMU message.
    time : float
        The time the instance is at.
    """

    def __init__(self, fmu, *, unzip_dir=None, instance_name: str = "aero", parameters: dict | None = None,
                 logging_on: bool = True, model_description=None):
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Slave

        self._own_dir = unzip_dir is None
        self.unzip_dir = Path(extract(str(fmu)) if unzip_dir is None else unzip_dir)
        self.model_description = model_description or read_model_description(str(self.unzip_dir))
        self.messages: list[tuple[int, str, str]] = []
        self._callbacks = _callbacks(self.messages)
        self.fmu = FMU2Slave(guid=self.model_description.guid, unzipDirectory=str(self.unzip_dir),
                             modelIdentifier=self.model_description.coSimulation.modelIdentifier,
                             instanceName=instance_name)
        self._vars = {v.name: (v.valueReference, v.type) for v in self.model_description.modelVariables}
        self.fmu.instantiate(callbacks=self._callbacks, loggingOn=logging_on)
        self.time = 0.0
        self._closed = False
        if parameters:
            self.set(**parameters)

    # -- values by name ----------------------------------------------------------------------------
    def vr(self, name: str) -> int:
        """Value reference of ``name`` (KeyError naming the FMU if it has no such variable)."""
        try:
            return self._vars[name][0]
        except KeyError:
            raise KeyError(f"{self.model_description.modelName}: no variable {name!r}") from None

    def set(self, **values) -> None:
        """Set variables by name: one fmi2Set<Type> call per type, in the order given.

        A master's batched call; one call per value costs a C/Python round trip each. A name the FMU does
        not have raises a KeyError naming the FMU.
        """
        batches: dict[str, tuple[list, list]] = {}
        for name, value in values.items():
            vr = self.vr(name)  # a KeyError naming the FMU for a name it does not have
            vrs, vals = batches.setdefault(self._vars[name][1], ([], []))
            vrs.append(vr)
            vals.append(value)
        for type_name, (vrs, vals) in batches.items():
            if type_name == "Real":
                self.fmu.setReal(vrs, [float(v) for v in vals])
            elif type_name == "Integer":
                self.fmu.setInteger(vrs, [int(v) for v in vals])
            elif type_name == "Boolean":
                self.fmu.setBoolean(vrs, [bool(v) for v in vals])
            else:
                self.fmu.setString(vrs, [str(v) for v in vals])

    def get(self, *names):
        """The values of the variables ``names`` (one value for one name, else a list; strings decoded)."""
        out = []
        for name in names:
            vr = self.vr(name)
            getter = {"Real": self.fmu.getReal, "Integer": self.fmu.getInteger,
                      "Boolean": self.fmu.getBoolean, "String": self.fmu.getString}[self._vars[name][1]]
            value = getter([vr])[0]
            out.append(value.decode() if isinstance(value, bytes) else value)
        return out[0] if len(out) == 1 else out

    # -- life cycle --------------------------------------------------------------------------------
    def initialise(self, start_time: float = 0.0, **initial_inputs) -> None:
        """setupExperiment, enter/exit initialisation mode, with the inputs at the start time."""
        self.fmu.setupExperiment(startTime=start_time)
        self.fmu.enterInitializationMode()
        if initial_inputs:
            self.set(**initial_inputs)
        self.fmu.exitInitializationMode()
        self.time = start_time

    def step(self, step_size: float, /, **inputs) -> bool:
        """Set ``inputs``, then doStep(time, step_size).

        Parameters
        ----------
        step_size : float
            The communication step.
        **inputs
            The state at the end of the step (``h`` is the heave).

        Returns
        -------
        bool
            True on success; a failed step (fmi2Discard or worse) returns False and leaves ``time`` where
            it was.
        """
        from fmpy.fmi1 import FMICallException

        if inputs:
            self.set(**inputs)
        try:
            self.fmu.doStep(currentCommunicationPoint=self.time, communicationStepSize=step_size)
        except FMICallException:
            return False
        self.time = self.time + step_size
        return True

    # -- FMU state ---------------------------------------------------------------------------------
    def get_state(self):
        """``(FMU state, time)``: an fmi2GetFMUstate and the session's time."""
        return self.fmu.getFMUstate(), self.time

    def set_state(self, saved) -> None:
        """Restore ``saved`` (from :meth:`get_state`), the time included."""
        state, self.time = saved
        self.fmu.setFMUstate(state)

    def free_state(self, saved) -> None:
        """Free the FMU state of ``saved``."""
        self.fmu.freeFMUstate(saved[0])

    def serialize(self) -> bytes:
        """The serialized current FMU state."""
        state = self.fmu.getFMUstate()
        try:
            return bytes(self.fmu.serializeFMUstate(state))
        finally:
            self.fmu.freeFMUstate(state)

    def deserialize(self, data: bytes, time: float) -> None:
        """Restore a serialized FMU state, and set the session's time to ``time``."""
        state = self.fmu.deSerializeFMUstate(data)
        try:
            self.fmu.setFMUstate(state)
        finally:
            self.fmu.freeFMUstate(state)
        self.time = time

    def close(self) -> None:
        """Terminate and free the instance (once), removing the extraction folder if the session made it."""
        if self._closed:
            return
        self._closed = True
        try:
            self.fmu.terminate()
        except Exception:
            pass
        self.fmu.freeInstance()
        if self._own_dir:
            import shutil

            shutil.rmtree(self.unzip_dir, ignore_errors=True)

    def __enter__(self) -> "SlaveSession":
        """The session."""
        return self

    def __exit__(self, *exc) -> None:
        """Close the session."""
        self.close()


def _callbacks(sink: list):
    """fmi2CallbackFunctions whose logger appends (status, category, message) to ``sink``."""
    from fmpy import fmi2

    def logger(env, instance, status, category, message):
        # the message is a printf format (FMI 2.0); the FMU escapes '%' as '%%' and passes no arguments
        """The FMU logger: decode the message ('%%' back to '%') and keep it."""
        text = (message or b"").decode(errors="replace").replace("%%", "%")
        sink.append((int(status), (category or b"").decode(errors="replace"), text))

    cb = fmi2.fmi2CallbackFunctions()
    cb.logger = fmi2.fmi2CallbackLoggerTYPE(logger)
    cb.allocateMemory = fmi2.fmi2CallbackAllocateMemoryTYPE(fmi2.calloc)
    cb.freeMemory = fmi2.fmi2CallbackFreeMemoryTYPE(fmi2.free)
    return cb

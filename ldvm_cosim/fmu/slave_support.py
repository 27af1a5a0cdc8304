"""What the pythonfmu slaves (FMI 2.0 and FMI 3.0) share: guarded methods, a logger, sys.path care.

The slaves in ``interface/`` delegate everything to :class:`ldvm_cosim.fmu.adapter.AeroAdapter`;
this module holds the few FMI-side helpers that both need:

* :func:`guard` — a method decorator: any exception is logged through the adapter and turned into
  a neutral return value (an exception reaching pythonfmu makes the instance unusable and the host
  crash later);
* :func:`make_emit` — a logger into pythonfmu's message queue that holds no reference to the slave
  (so a freed instance is released at once) and, for FMI 2.0, escapes ``%`` (FMI 2.0 loggers treat
  the message as a printf format);
* :func:`neutral` — the value a getter returns for a reference it cannot serve;
* :func:`tidy_sys_path` — pythonfmu inserts the resources folder into ``sys.path`` once per
  instance; keep one occurrence.
"""

from __future__ import annotations

import sys

__all__ = ["guard", "make_emit", "neutral", "tidy_sys_path", "discard"]

_CATEGORY = {0: "logAll", 1: "logStatusWarning", 2: "logStatusDiscard", 3: "logStatusError"}


def make_emit(queue: list, make_message, statuses: dict, printf_escape: bool = True):
    """``emit(status, text)`` appending ``make_message(fmi_status, category, text)`` to ``queue``;
    ``statuses`` maps the adapter's 0…3 to the binding's status enum. ``printf_escape``: FMI 2.0
    loggers format the message like printf (escape ``%``); FMI 3.0 ones take it as it is."""
    fallback = statuses[3]

    def emit(status, message):
        text = str(message)
        if printf_escape:
            text = text.replace("%", "%%")
        queue.append(make_message(statuses.get(status, fallback), _CATEGORY.get(status, "logAll"), text))

    return emit


def discard(status, message) -> None:
    """A logger that drops everything (used while an instance is being destroyed)."""


def guard(method_name: str, default=None):
    """Decorate a slave method: on any exception, log it and return ``default`` (called with the
    method's arguments when callable)."""

    def decorate(fn):
        def wrapper(self, *args):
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
    """Getter fallback: NaN, 0, false or '' for each requested reference."""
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

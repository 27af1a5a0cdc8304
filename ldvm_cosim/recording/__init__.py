"""Recording runs to MCAP (protobuf messages) and reading, recovering and replaying them.

::

    from ldvm_cosim.recording import Recorder, read_recording, recover

    with Recorder(solver, "run.mcap", snapshot_every=10) as rec:
        loads = rec.step(state, dt)
    run = read_recording("run.mcap")
    run.steps.cl, run.snapshots.at_step(100).x, run.config
    recover("killed.mcap", "whole.mcap")

The file format is described in ``recordings/README.md``; the schema in :mod:`.schema`. Viewing in
Rerun (``ldvm-cosim view run.mcap``) lives in :mod:`.replay` and :mod:`.live`, which import
``rerun`` only when used.
"""

from .reader import IncompleteRecordingError, Recording, Snapshots, StepTable, WakeSnapshot, read_recording
from .recover import RecoveryReport, recover
from .writer import Recorder

__all__ = [
    "Recorder",
    "read_recording",
    "recover",
    "Recording",
    "RecoveryReport",
    "StepTable",
    "Snapshots",
    "WakeSnapshot",
    "IncompleteRecordingError",
]

"""The FMU state bytes (``ldvm_cosim.fmu.fmustate``): framed, checksummed, old formats named.

Every single-bit flip, every truncation and any appended byte of a serialized state must be refused
with a ``ValueError`` before anything is parsed; a format-1 state (no checksum) is refused with a
message saying so. Also the adapters' refusal of a non-finite ``setupExperiment`` start time.
These run without pythonfmu (the slave-level statuses are in tests/test_fmu_fuzz.py).
"""

from __future__ import annotations

import json
import math
import struct

import pytest

from ldvm_cosim import BodyState
from ldvm_cosim.fmu import fmustate
from ldvm_cosim.fmu.aero.adapter import AeroAdapter
from ldvm_cosim.fmu.section.adapter import STATE_MAGIC as SECTION_MAGIC
from ldvm_cosim.fmu.section.adapter import SectionAdapter
from ldvm_cosim.fmu.section.variables import VARIABLES as SECTION_VARIABLES


def _stepped_adapter(n=5):
    a = AeroAdapter()
    a.setup_experiment(0.0)
    a.enter_initialisation()
    a.exit_initialisation()
    for k in range(n):
        a.set("Real", [0], [0.01 * (k + 1)])
        assert a.do_step(a.time, 0.015)
    return a


@pytest.fixture(scope="module")
def blob():
    return fmustate.to_bytes(_stepped_adapter().get_state(), "test")


def test_frame_layout(blob):
    assert blob[:8] == fmustate.MAGIC
    version, kind, length = struct.unpack_from("<HHQ", blob, 8)
    assert (version, kind) == (fmustate.FORMAT, fmustate.DIGEST_BLAKE2B_16) == (2, 1)
    assert length == len(blob) - fmustate.FRAME_SIZE
    import hashlib

    assert blob[20:36] == hashlib.blake2b(blob[:20] + blob[36:], digest_size=16).digest()
    state = fmustate.from_bytes(blob)
    assert fmustate.to_bytes(state, "test") == blob


def test_every_bit_flip_is_refused(blob):
    # all bits of the frame and the JSON header, then every 97th bit of the solver blob
    n_bits = len(blob) * 8
    (head,) = struct.unpack_from("<I", blob, fmustate.FRAME_SIZE)
    dense = (fmustate.FRAME_SIZE + 4 + head) * 8
    bits = list(range(dense)) + list(range(dense, n_bits, 97))
    for bit in bits:
        bad = bytearray(blob)
        bad[bit // 8] ^= 1 << (bit % 8)
        with pytest.raises(ValueError, match="FMU state"):
            fmustate.from_bytes(bytes(bad))
    assert len(bits) > 1000
    print(f"\nFMU state: {len(bits)} single-bit flips of a {len(blob)}-byte state, all refused")


@pytest.mark.parametrize("cut", [0, 7, 12, 35, 36, 37, -1])
def test_truncated_or_extended_is_refused(blob, cut):
    with pytest.raises(ValueError, match="FMU state"):
        fmustate.from_bytes(blob[:cut] if cut else blob + b"\0")


def test_format_1_is_named(blob):
    payload = blob[fmustate.FRAME_SIZE:]
    (n,) = struct.unpack_from("<I", payload, 0)
    header = json.loads(payload[4 : 4 + n])
    header["format"] = 1
    head = json.dumps(header, allow_nan=True).encode()
    old = fmustate.MAGIC + struct.pack("<I", len(head)) + head + payload[4 + n :]
    with pytest.raises(ValueError, match="format 1 .*before state checksums"):
        fmustate.from_bytes(old)


def test_other_model_magic_is_refused(blob):
    with pytest.raises(ValueError, match="bad magic"):
        fmustate.from_bytes(blob, variables=SECTION_VARIABLES, magic=SECTION_MAGIC)


def test_refused_state_leaves_the_adapter_unchanged(blob):
    a = _stepped_adapter(3)
    before = (list(a.values), a.phase, a.start_time, a.time, a.solver.get_state())
    bad = bytearray(blob)
    bad[-5] ^= 0x10
    try:
        state = fmustate.from_bytes(bytes(bad))
    except ValueError as exc:
        state = fmustate.InvalidState(str(exc))
    assert a.set_state(state) is False
    after = (list(a.values), a.phase, a.start_time, a.time, a.solver.get_state())
    last_error = a._names.index("last_error")
    assert "checksum" in a.values[last_error]
    before[0][last_error] = after[0][last_error]  # the refusal is reported there, nothing else moves
    assert before == after


@pytest.mark.parametrize("adapter_class", [AeroAdapter, SectionAdapter])
@pytest.mark.parametrize("start", [math.nan, math.inf, -math.inf])
def test_non_finite_start_time_is_refused(adapter_class, start):
    logged = []
    a = adapter_class(lambda status, message: logged.append((status, message)))
    assert a.setup_experiment(2.0) is True
    assert a.setup_experiment(start) is False
    assert (a.start_time, a.time) == (2.0, 2.0)
    assert logged and logged[-1][0] == 3 and "startTime" in logged[-1][1]
    a.enter_initialisation()
    a.exit_initialisation()
    assert a.do_step(2.0, 0.015)  # the instance still steps from where it is

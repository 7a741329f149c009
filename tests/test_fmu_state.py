"""FMU state: rollback and serialization, and the refusal of bad states
(docs/ROBUSTNESS.md, part 5).

* fmi2GetFMUstate / fmi2SetFMUstate and fmi2SerializeFMUstate /
  fmi2DeSerializeFMUstate at random points give a bit-identical
  continuation: in the same instance, in a fresh instance, and in another
  process.
* Truncated, extended, corrupted (every single byte flipped), wrong-version,
  wrong-state and other-model blobs are refused with fmi2Error and a message,
  and the instance can still restore a good state afterwards.
* Freeing a state twice, or a state that is not the instance's, returns
  fmi2Error without crashing.

The loop FMU (AttitudeLoop, both flavours) goes through all of it: its rollback
scenarios are its parts' (prefixed), with two loop sub-steps per step.
"""
import ctypes
import math
import random
import struct

import pytest

from fmu_fixtures import (BLOB_CHECKSUM_OFFSET, BLOB_GUID_OFFSET, BLOB_HEADER, BLOB_TIME_OFFSET,
                          BLOB_VERSION_OFFSET, ALL_FMUS, LOOPS, MODELS, Instance, blob_parts, fmi2Error,
                          fmi2FMUstate, fmi2OK, isolated, real_outputs, run_isolated, with_checksum)

PLANT, CONTROLLER = MODELS
STEP = 0.05
STEPS = 120
STATE_FIELD = 96  # int32 state-machine state, in the header

SETUPS = {
    # (parameters, input names): a scenario per parameterization / law
    f"{PLANT}-{p}": (PLANT, {"parameterization": p, "J[1,1]": 2.0, "J[2,2]": 3.0, "J[1,2]": 0.1, "J[2,1]": 0.1,
                             "omega_start[1]": 0.05, "omega_start[3]": -0.02, "internalStep": 0.01},
                     ["M_c[1]", "M_c[2]", "M_c[3]"])
    for p in (1, 2, 3, 4)
}
SETUPS.update({
    f"{CONTROLLER}-{law}": (CONTROLLER, {"law": law, "program": True, "Phi_amplitude[2]": 0.2,
                                         "Phi_period[2]": 20.0, "feedforward": True},
                            ["Phi[1]", "Phi[2]", "omega[1]", "omega[2]", "omega[3]", "q[1]", "sigma[2]"])
    for law in (1, 2, 3, 4)
})
SETUPS.update({
    # the loop (no inputs): both parts' setups, prefixed, with two sub-steps per step
    f"{loop}-{k}": (loop, {f"plant.{name}": value for name, value in SETUPS[f"{PLANT}-{k}"][1].items()}
                    | {f"controller.{name}": value for name, value in SETUPS[f"{CONTROLLER}-{k}"][1].items()}
                    | {"loopStep": STEP / 2}, [])
    for loop in LOOPS for k in (1, 2, 3, 4)
})


def _inputs(names, k):
    """Deterministic, irregular inputs for step k (the same in every run)."""
    rng = random.Random(1000 + k)
    return [0.05 * rng.uniform(-1.0, 1.0) for _ in names]


def _start(key):
    model, parameters, _ = SETUPS[key]
    fmu = Instance(model)
    assert fmu.initialize(parameters) == fmi2OK, fmu.messages
    return fmu


def _steps(fmu, key, first, last):
    """Steps first..last-1 with their inputs: the outputs after each, as hex strings."""
    _, _, names = SETUPS[key]
    rows = []
    for k in range(first, last):
        assert not names or fmu.set_reals(names, _inputs(names, k)) == fmi2OK
        assert fmu.step(k * STEP, STEP) == fmi2OK, fmu.messages[-2:]
        rows.append([v.hex() for v in fmu.get(real_outputs(fmu.model))])
    return rows


def _rollback(key, seed):
    rng = random.Random(seed)
    points = sorted(rng.sample(range(1, STEPS - 1), 4))
    fmu = _start(key)
    reference, saved, blobs = [], {}, {}
    for k in range(STEPS):
        if k in points:
            status, state = fmu.get_state()
            assert status == fmi2OK
            saved[k] = state
            status, blobs[k] = fmu.serialize(state)
            assert status == fmi2OK
        reference += _steps(fmu, key, k, k + 1)
    for k in points:
        # the same instance: fmi2SetFMUstate
        assert fmu.set_state(saved[k]) == fmi2OK
        assert _steps(fmu, key, k, STEPS) == reference[k:], f"rollback to step {k}"
        # the same instance: a deserialized copy
        status, copy = fmu.deserialize(blobs[k])
        assert status == fmi2OK
        assert fmu.set_state(copy) == fmi2OK
        assert _steps(fmu, key, k, STEPS) == reference[k:], f"deserialized rollback to step {k}"
        assert fmu.free_state(copy) == fmi2OK
        # a fresh instance, never initialised
        model = SETUPS[key][0]
        other = Instance(model)
        status, theirs = other.deserialize(blobs[k])
        assert status == fmi2OK
        assert other.set_state(theirs) == fmi2OK
        status, time = other.real_status()
        assert status == fmi2OK and time == pytest.approx(k * STEP, abs=1e-12)
        assert _steps(other, key, k, STEPS) == reference[k:], f"fresh instance from step {k}"
        other.free()
    for state in saved.values():
        assert fmu.free_state(state) == fmi2OK
    fmu.free()
    return points, reference, blobs


@pytest.mark.parametrize("key", list(SETUPS))
@pytest.mark.parametrize("seed", [1, 2])
def test_rollback_at_random_points_is_bit_identical(key, seed):
    points, reference, blobs = isolated(_rollback, key, seed, timeout=300)
    # and in another process: the blob restored in a fresh process continues the same way
    k = points[0]

    def elsewhere():
        other = Instance(SETUPS[key][0])
        status, state = other.deserialize(blobs[k])
        assert status == fmi2OK and other.set_state(state) == fmi2OK
        return _steps(other, key, k, STEPS)

    assert run_isolated(elsewhere) == reference[k:]


def _state_survives_reset_and_many_states(model):
    fmu = Instance(model)
    assert fmu.initialize() == fmi2OK
    assert fmu.step(0.0, 0.5) == fmi2OK
    outputs = fmu.get(real_outputs(model))
    status, state = fmu.get_state()
    assert status == fmi2OK
    assert fmu.reset() == fmi2OK  # back to instantiated; the state stays valid until freed
    assert fmu.set_state(state) == fmi2OK
    assert fmu.real_status() == (fmi2OK, 0.5)
    assert fmu.get(real_outputs(model)) == outputs
    # a state reused: fmi2GetFMUstate into a live state overwrites it in place
    assert fmu.step(0.5, 0.5) == fmi2OK
    address = state.value
    status, state = fmu.get_state(state)
    assert status == fmi2OK and state.value == address
    assert fmu.set_state(state) == fmi2OK and fmu.real_status() == (fmi2OK, 1.0)
    # many states at once, freed in a shuffled order
    many = []
    for _ in range(1000):
        status, s = fmu.get_state()
        assert status == fmi2OK
        many.append(s)
    assert len({s.value for s in many}) == 1000
    random.Random(7).shuffle(many)
    for s in many:
        assert fmu.free_state(s) == fmi2OK and s.value is None
    assert fmu.free_state(state) == fmi2OK
    fmu.free()


@pytest.mark.parametrize("model", ALL_FMUS)
def test_states_survive_reset_are_reusable_and_many(model):
    isolated(_state_survives_reset_and_many_states, model)


# ---------------------------------------------------------------- refusals

def _instance_with_blob(model):
    fmu = Instance(model)
    assert fmu.initialize() == fmi2OK
    assert fmu.step(0.0, 0.1) == fmi2OK
    status, good = fmu.get_state()
    assert status == fmi2OK
    status, blob = fmu.serialize(good)
    assert status == fmi2OK
    return fmu, good, blob


def _refused(fmu, blob, *expected, size=None):
    mark = fmu.mark()
    status, state = fmu.deserialize(blob, size)
    errors = fmu.errors_since(mark)
    assert status == fmi2Error, "a bad blob was accepted"
    assert state.value is None, "a refused blob returned a state"
    assert any(all(part in text for part in expected) for text in errors), errors
    return errors


def _every_byte_flipped(model):
    fmu, good, blob = _instance_with_blob(model)
    header_size = BLOB_HEADER.size
    assert len(blob) > header_size
    for flip in (0xFF, 0x01, 0x80):
        for i in range(len(blob)):
            bad = bytearray(blob)
            bad[i] ^= flip
            if i >= header_size:
                _refused(fmu, bytes(bad), "fmi2DeSerializeFMUstate: the blob is corrupted (checksum mismatch)")
            else:
                _refused(fmu, bytes(bad), "fmi2DeSerializeFMUstate: ")
    # the instance (now in the error state) still restores the good state and goes on
    assert fmu.set_state(good) == fmi2OK
    assert fmu.step(0.1, 0.1) == fmi2OK
    fmu.free()
    return 3 * len(blob)


@pytest.mark.parametrize("model", ALL_FMUS)
def test_every_single_byte_corruption_is_refused(model):
    tried = isolated(_every_byte_flipped, model, timeout=300)
    assert tried > 3 * 600


def _bad_blobs(model):
    fmu, good, blob = _instance_with_blob(model)
    n = len(blob)
    # truncated and extended
    for size in (0, 1, BLOB_HEADER.size - 1, BLOB_HEADER.size, n // 2, n - 1):
        _refused(fmu, blob[:size], "the blob has the wrong size for this FMU")
    _refused(fmu, blob + b"\0", "the blob has the wrong size for this FMU")
    _refused(fmu, blob, "the blob has the wrong size for this FMU", size=n + 64)  # a size larger than the buffer
    mark = fmu.mark()
    assert fmu.dll.fmi2DeSerializeFMUstate(fmu.c, None, n, ctypes.byref(fmi2FMUstate())) == fmi2Error
    assert "fmi2DeSerializeFMUstate: serializedState is NULL" in fmu.errors_since(mark)
    # a forged field, checksum recomputed so that only that field is wrong
    forged = bytearray(blob)
    struct.pack_into("<I", forged, BLOB_VERSION_OFFSET, 2)
    _refused(fmu, with_checksum(forged), "unsupported state format version")
    forged = bytearray(blob)
    forged[0:8] = b"OTHERFMU"
    _refused(fmu, with_checksum(forged), "the blob is not a serialized FMU state of this project")
    forged = bytearray(blob)
    forged[BLOB_GUID_OFFSET + 1] ^= 0x01
    _refused(fmu, with_checksum(forged), "the blob is a state of another model (GUID differs)")
    for state in (0, 3, 1 << 4, 1 << 9, 1 << 12, -1):  # none, two states, stepInProgress, fatal, no state
        forged = bytearray(blob)
        struct.pack_into("<i", forged, STATE_FIELD, state)
        _refused(fmu, with_checksum(forged), "the blob holds no valid state-machine state")
    forged = bytearray(blob)
    struct.pack_into("<d", forged, BLOB_TIME_OFFSET, 123.0)
    _refused(fmu, bytes(forged), "checksum mismatch")  # a forged time without the checksum
    forged = bytearray(blob)
    struct.pack_into("<Q", forged, BLOB_CHECKSUM_OFFSET, 0)
    _refused(fmu, bytes(forged), "checksum mismatch")
    # an intact blob is still accepted after all that, and restores
    status, state = fmu.deserialize(blob)
    assert status == fmi2OK and fmu.set_state(state) == fmi2OK
    assert fmu.real_status() == (fmi2OK, 0.1)
    fmu.free()


@pytest.mark.parametrize("model", ALL_FMUS)
def test_truncated_forged_and_wrong_version_blobs_are_refused(model):
    isolated(_bad_blobs, model)


def _other_model(model):
    other = CONTROLLER if model == PLANT else PLANT  # the loop's other model: the plant
    fmu, good, blob = _instance_with_blob(model)
    them, their_state, their_blob = _instance_with_blob(other)
    # the other model's blob as it is (a different size) ...
    _refused(fmu, their_blob, "the blob has the wrong size for this FMU")
    # ... and cut or padded to this model's size, with a valid checksum: its GUID is refused
    fitted = bytearray(their_blob[:len(blob)].ljust(len(blob), b"\0"))
    struct.pack_into("<I", fitted, 12, len(blob) - BLOB_HEADER.size)
    _refused(fmu, with_checksum(fitted), "the blob is a state of another model (GUID differs)")
    # the other model's live state: not this instance's
    mark = fmu.mark()
    assert fmu.set_state(their_state) == fmi2Error
    assert fmu.free_state(their_state) == fmi2Error
    assert any("FMUstate is not a live state of this instance" in t for t in fmu.errors_since(mark))
    assert them.free_state(their_state) == fmi2OK  # still the other instance's
    them.free()
    fmu.free()


@pytest.mark.parametrize("model", ALL_FMUS)
def test_other_models_blobs_and_states_are_refused(model):
    isolated(_other_model, model)


def _double_and_foreign_free(model):
    fmu, good, blob = _instance_with_blob(model)
    # twice through the same variable: the first free sets it to NULL, the second is a no-op (FMI 2.0)
    status, state = fmu.get_state()
    assert fmu.free_state(state) == fmi2OK and state.value is None
    assert fmu.free_state(state) == fmi2OK
    # twice through a copy of the pointer: refused
    status, state = fmu.get_state()
    copy = fmi2FMUstate(state.value)
    assert fmu.free_state(state) == fmi2OK
    mark = fmu.mark()
    assert fmu.free_state(copy) == fmi2Error
    assert ("fmi2FreeFMUstate: FMUstate is not a live state of this instance (freed already, or from elsewhere)"
            in fmu.errors_since(mark))
    assert copy.value is not None  # a refused free leaves the pointer alone
    for call in (lambda s: fmu.set_state(s), lambda s: fmu.serialize(s)[0]):
        assert call(copy) == fmi2Error
    # a state of another instance of the same model
    sibling, sibling_state, _ = _instance_with_blob(model)
    assert fmu.free_state(sibling_state) == fmi2Error
    assert fmu.set_state(sibling_state) == fmi2Error
    assert sibling.set_state(sibling_state) == fmi2OK  # untouched
    sibling.free()
    # pointers that were never states: a Python buffer, a stack-like small address, NULL
    buffer = ctypes.create_string_buffer(4096)
    for pointer in (ctypes.addressof(buffer), 8, 2**63):
        foreign = fmi2FMUstate(pointer)
        assert fmu.free_state(foreign) == fmi2Error
        assert fmu.set_state(foreign) == fmi2Error
        assert fmu.serialize(foreign)[0] == fmi2Error
        reuse = fmi2FMUstate(pointer)
        assert fmu.get_state(reuse)[0] == fmi2Error  # fmi2GetFMUstate into a foreign *FMUstate
        assert fmu.dll.fmi2DeSerializeFMUstate(fmu.c, blob, len(blob), ctypes.byref(reuse)) == fmi2Error
    assert fmu.set_state(fmi2FMUstate()) == fmi2Error
    assert fmu.dll.fmi2FreeFMUstate(fmu.c, None) == fmi2Error
    assert fmu.dll.fmi2GetFMUstate(fmu.c, None) == fmi2Error
    # after all that: the good state still restores
    assert fmu.set_state(good) == fmi2OK and fmu.step(0.1, 0.1) == fmi2OK
    fmu.free()


@pytest.mark.parametrize("model", ALL_FMUS)
def test_double_free_and_foreign_states_are_refused_without_crashing(model):
    isolated(_double_and_foreign_free, model)


def _serialization_sizes(model):
    fmu, good, blob = _instance_with_blob(model)
    size = ctypes.c_size_t()
    assert fmu.dll.fmi2SerializedFMUstateSize(fmu.c, good, ctypes.byref(size)) == fmi2OK
    assert size.value == len(blob)
    header, data = blob_parts(blob)
    assert header["data_size"] == len(data) and header["time"] == 0.1
    buffer = ctypes.create_string_buffer(len(blob) + 8)
    for wrong in (len(blob) - 1, len(blob) + 1, 0):
        mark = fmu.mark()
        assert fmu.dll.fmi2SerializeFMUstate(fmu.c, good, buffer, wrong) == fmi2Error
        assert any("need a buffer of the serialized state size" in t for t in fmu.errors_since(mark))
    assert fmu.dll.fmi2SerializeFMUstate(fmu.c, good, None, len(blob)) == fmi2Error
    assert fmu.dll.fmi2SerializedFMUstateSize(fmu.c, good, None) == fmi2Error
    fmu.free()


@pytest.mark.parametrize("model", ALL_FMUS)
def test_serialization_sizes_are_checked(model):
    isolated(_serialization_sizes, model)


def test_a_state_restores_the_state_machine_state_too():
    """A state taken in initializationMode, restored after the run, is in
    initializationMode again: its outputs come from the start values."""
    def case():
        fmu = Instance(PLANT)
        assert fmu.setup(0.0, None) == fmi2OK and fmu.enter() == fmi2OK
        assert fmu.set({"omega_start[2]": 0.3}) == fmi2OK
        status, early = fmu.get_state()
        assert fmu.exit() == fmi2OK and fmu.step(0.0, 1.0) == fmi2OK
        moved = fmu.get(["Lambda[2]", "omega[2]"])
        assert fmu.set_state(early) == fmi2OK
        assert fmu.get(["Lambda[2]", "omega[2]"]) == [0.0, 0.3]  # the start attitude, start rate
        assert fmu.set({"omega_start[2]": 0.1}) == fmi2OK  # parameters settable again
        assert fmu.exit() == fmi2OK and fmu.step(0.0, 1.0) == fmi2OK
        assert fmu.get(["omega[2]"]) != moved[1:]
        assert not math.isnan(fmu.get(["Lambda[2]"])[0])
        fmu.free()
    isolated(case)

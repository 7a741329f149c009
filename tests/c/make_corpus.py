"""Writes the seed corpus of the libFuzzer targets into tests/c/corpus/
(docs/ROBUSTNESS.md, part 7):

    .venv/bin/python tests/c/make_corpus.py

fuzz_state/: serialized states of the plant, the controller and the loop
(AttitudeLoop, flag bit 5) in every reachable state, raw and with all repair
flags set (see fuzz_state.c); fuzz_calls/: call
sequences that reach every state, save and restore states, and cross the
singularities (opcodes of fuzz_calls.c). The seeds only speed the fuzzer up:
a seed that no longer matches the FMUs (a changed interface) is still a
valid input."""
import struct
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
sys.path.insert(0, str(HERE.parents[1]))

from fmu_fixtures import LOOP, MODELS, Instance, description  # noqa: E402

LOOP_FLAG = 0x20  # fuzz_state.c: flags bit 5

CORPUS = HERE / "corpus"

# fuzz_calls.c opcodes (enum op)
(SET_REAL, SET_INTEGER, SET_BOOLEAN, GET_REAL, GET_INTEGER, GET_BOOLEAN, SETUP, ENTER, EXIT, STEP, STEP_AT,
 TERMINATE, RESET, GET_STATE, SET_STATE, FREE_STATE, SERIALIZE, DESERIALIZE, STATUS, DEBUG_LOGGING,
 UNSUPPORTED, SET_MANY, GET_STRING, REINSTANTIATE, INITIALIZE) = range(25)
# indices into take_real's table of interesting values
R_ZERO, R_ONE, R_MINUS_ONE, R_TENTH, R_HALF_PI, R_GAMMA_MAX, R_156, R_PI, R_NAN, R_INF = 0, 2, 3, 9, 16, 18, 19, 20, 25, 26
I_ONE, I_TWO, I_THREE, I_FOUR, I_FIVE = 1, 2, 3, 4, 5


def index(model, name):
    """The byte that makes pick_vr choose `name` (its position in modelDescription.xml)."""
    return list(description(model).variables).index(name)


def blob(model, state):
    fmu = Instance(model)
    if state >= 1:
        fmu.setup(0.0, 100.0)
        fmu.enter()
    if state >= 2:
        fmu.exit()
        fmu.step(0.0, 0.1)
    if state == 3:
        fmu.step(42.0, 0.1)  # the error state
    data = fmu.snapshot()
    fmu.free()
    return data


def main():
    (CORPUS / "fuzz_state").mkdir(parents=True, exist_ok=True)
    (CORPUS / "fuzz_calls").mkdir(parents=True, exist_ok=True)
    for number, model in [*enumerate(MODELS), (LOOP_FLAG, LOOP)]:
        for state in range(4):
            data = blob(model, state)
            for flags in (0, 0x1E):
                seed = bytes([number | flags, state]) + data
                (CORPUS / "fuzz_state" / f"{model}-state{state}-flags{(number & LOOP_FLAG) | flags:02x}").write_bytes(seed)
        if model == LOOP:
            continue
        ops = {
            "run": [INITIALIZE, STEP, 0, STEP, 1, GET_REAL, GET_INTEGER, GET_BOOLEAN, STATUS, 2, TERMINATE],
            "states": [INITIALIZE, STEP, 0, GET_STATE, 0, STEP, 1, GET_REAL, SET_STATE, 0, SERIALIZE, 0,
                       DESERIALIZE, 1, 0, 0, SET_STATE, 1, STEP, 0, FREE_STATE, 0, FREE_STATE, 0,
                       DESERIALIZE, 2, 0x80, 50, DESERIALIZE, 2, 0x11, 77, GET_REAL],
            "errors": [STEP, 0, INITIALIZE, STEP_AT, R_PI, R_TENTH, 0, GET_REAL, RESET, ENTER, EXIT,
                       STEP_AT, R_ZERO, R_ZERO, 1, RESET, SET_REAL, 0, R_NAN, UNSUPPORTED, 0, 0,
                       DEBUG_LOGGING, 7, 0, 4, 5, GET_STRING, 0, 1, REINSTANTIATE, INITIALIZE, STEP, 2],
        }
        if model == "SpacecraftPlant":
            euler = [SET_INTEGER, index(model, "parameterization"), I_ONE,
                     SET_INTEGER, index(model, "referenceFrame"), I_TWO,
                     SET_BOOLEAN, index(model, "gravityGradient"), 0,
                     SET_REAL, index(model, "Phi_start[1]"), 0xc0] + list(struct.pack(">d", 1.5)) + [
                     SET_REAL, index(model, "omega_start[1]"), R_ONE, INITIALIZE]
            ops["euler-singular"] = euler + [STEP, 1, STATUS, 2, STEP, 0, TERMINATE, RESET]
            ops["rodrigues"] = [SET_INTEGER, index(model, "parameterization"), I_THREE,
                                SET_REAL, index(model, "omega_start[3]"), R_ONE, INITIALIZE] + [STEP, 2] * 4
            ops["mrp"] = [SET_INTEGER, index(model, "parameterization"), I_FOUR,
                          SET_REAL, index(model, "omega_start[2]"), R_ONE, INITIALIZE] + [STEP, 2] * 4
            ops["quaternion-zero"] = [SET_INTEGER, index(model, "parameterization"), I_TWO,
                                      SET_REAL, index(model, "Lambda_start[1]"), R_ZERO, INITIALIZE, GET_REAL]
        else:
            ops["euler-singular"] = [SET_INTEGER, index(model, "law"), I_ONE, INITIALIZE,
                                     SET_REAL, index(model, "Phi[1]"), R_156, GET_REAL, STEP, 0, STATUS, 2]
            ops["quaternion-input"] = [SET_INTEGER, index(model, "law"), I_TWO, INITIALIZE,
                                       SET_REAL, index(model, "Lambda[1]"), R_ZERO, GET_REAL, STEP, 0]
            ops["program"] = [SET_BOOLEAN, index(model, "program"), 1,
                              SET_REAL, index(model, "Phi_amplitude[2]"), R_TENTH,
                              SET_INTEGER, index(model, "law"), I_FOUR, INITIALIZE] + [STEP, 0, GET_REAL] * 3
        for name, sequence in ops.items():
            (CORPUS / "fuzz_calls" / f"{model}-{name}").write_bytes(bytes([number] + sequence))
    print(f"seeds: {len(list((CORPUS / 'fuzz_state').iterdir()))} fuzz_state, "
          f"{len(list((CORPUS / 'fuzz_calls').iterdir()))} fuzz_calls in {CORPUS}")


if __name__ == "__main__":
    main()

/* libFuzzer target: the FMU state deserializer (docs/ROBUSTNESS.md, part 7).
 *
 * Input: byte 0 = flags, byte 1 = the state the instance is in before the
 * call, the rest = the blob given to fmi2DeSerializeFMUstate.
 *   flags bit 0    the FMU: 0 SpacecraftPlant, 1 AttitudeController (unless bit 5)
 *   flags bit 1    write this FMU's GUID into the blob
 *   flags bit 2    write the right magic and format version
 *   flags bit 3    write the right data size and pad / cut the blob to this FMU's size
 *   flags bit 4    recompute the checksum (last, over the repaired blob)
 *   flags bit 5    the FMU is AttitudeLoop (the closed loop, both parts' data in one state)
 * Without repairs the refusal paths are fuzzed; with them the contents of
 * accepted states (any bytes in the model data, time, state machine state).
 *
 * Invariants (abort = a crash report): every status is a valid fmi2Status;
 * every non-OK status comes with a logged message at least as severe; an
 * accepted blob restores with fmi2SetFMUstate, and fmi2GetFMUstate +
 * fmi2SerializeFMUstate of the restored instance gives back the same model
 * data, time, stop time and state; whatever the contents, reading every
 * variable and stepping the restored instance do not crash. */
#include <math.h>
#include <string.h>

#include "fuzz_common.h"

static fmi2Component instance_in(const fuzz_fmu *f, const fmi2CallbackFunctions *callbacks, int which, log_sink *sink)
{
    const fmu_lib *lib = &f->lib;
    fmi2Component c = fmu_instantiate(lib, "fuzz", callbacks, which & 4);
    if (!c) fuzz_fail("fmi2Instantiate failed");
    if ((which & 3) == 0) return c;
    fuzz_check("fmi2SetupExperiment", lib->SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2True, 100.0), sink);
    fuzz_check("fmi2EnterInitializationMode", lib->EnterInitializationMode(c), sink);
    if ((which & 3) == 1) return c;
    fuzz_check("fmi2ExitInitializationMode", lib->ExitInitializationMode(c), sink);
    if ((which & 3) == 3) fuzz_check("fmi2DoStep (wrong time)", lib->DoStep(c, 50.0, 0.1, fmi2True), sink);
    return c;
}

static void exercise(const fuzz_fmu *f, fmi2Component c, log_sink *sink)
{
    const fmu_lib *lib = &f->lib;
    static double reals[FMU_MAX_VARIABLES];
    static fmi2Integer integers[FMU_MAX_VARIABLES];
    static fmi2Boolean booleans[FMU_MAX_VARIABLES];
    log_sink_clear(sink);
    fuzz_check("fmi2GetReal(all)", lib->GetReal(c, f->real_vrs, f->n_real, reals), sink);
    log_sink_clear(sink);
    fuzz_check("fmi2GetInteger(all)", lib->GetInteger(c, f->integer_vrs, f->n_integer, integers), sink);
    log_sink_clear(sink);
    fuzz_check("fmi2GetBoolean(all)", lib->GetBoolean(c, f->boolean_vrs, f->n_boolean, booleans), sink);
    double time = 0.0;
    log_sink_clear(sink);
    const fmi2Status status = lib->GetRealStatus(c, fmi2LastSuccessfulTime, &time);
    fuzz_check("fmi2GetRealStatus", status, sink);
    if (status != fmi2OK) return;
    /* a step, unless the restored internal step or loop step would make it needlessly long */
    const unsigned steps[] = {f->internal_step_vr, f->loop_step_vr};
    for (int k = 0; k < 2; k++) {
        double step_size = 0.0;
        if (steps[k] == ~0u) continue;
        const fmi2Status got = lib->GetReal(c, &steps[k], 1, &step_size);
        if (got > fmi2Warning || !(0.01 / fabs(step_size) <= 2e4)) return;
    }
    log_sink_clear(sink);
    fuzz_check("fmi2DoStep", lib->DoStep(c, time, 0.01, fmi2True), sink);
    log_sink_clear(sink);
    fuzz_check("fmi2GetReal(all) after the step", lib->GetReal(c, f->real_vrs, f->n_real, reals), sink);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 2) return 0;
    const uint8_t flags = data[0], which = data[1];
    const fuzz_fmu *f = &fuzz_fmus()[flags & 32 ? FUZZ_LOOP : flags & 1];
    const fmu_lib *lib = &f->lib;
    log_sink sink = {0};
    log_sink_clear(&sink);
    const fmi2CallbackFunctions callbacks = log_sink_callbacks(&sink);
    fmi2Component c = instance_in(f, &callbacks, which, &sink);

    /* this FMU's blob size, from a state of its own */
    fmi2FMUstate own = NULL;
    size_t own_size = 0;
    fuzz_check("fmi2GetFMUstate", lib->GetFMUstate(c, &own), &sink);
    fuzz_check("fmi2SerializedFMUstateSize", lib->SerializedFMUstateSize(c, own, &own_size), &sink);
    fuzz_check("fmi2FreeFMUstate", lib->FreeFMUstate(c, &own), &sink);

    size_t n = size - 2;
    if (flags & 8) n = own_size;
    uint8_t *blob = calloc(n + 1, 1);
    memcpy(blob, data + 2, n < size - 2 ? n : size - 2);
    if ((flags & 2) && n >= BLOB_GUID + BLOB_GUID_CAPACITY) {
        memset(blob + BLOB_GUID, 0, BLOB_GUID_CAPACITY);
        memcpy(blob + BLOB_GUID, lib->guid, strlen(lib->guid));
    }
    if ((flags & 4) && n >= BLOB_DATA_SIZE) {
        const uint32_t version = 1;
        memcpy(blob + BLOB_MAGIC, "ATTFMUST", 8);
        memcpy(blob + BLOB_VERSION, &version, sizeof version);
    }
    if ((flags & 8) && n >= BLOB_HEADER) {
        const uint32_t data_size = (uint32_t)(n - BLOB_HEADER);
        memcpy(blob + BLOB_DATA_SIZE, &data_size, sizeof data_size);
    }
    uint64_t checksum;
    if ((flags & 16) && blob_checksum(blob, n, &checksum)) memcpy(blob + BLOB_CHECKSUM, &checksum, sizeof checksum);

    fmi2FMUstate state = NULL;
    log_sink_clear(&sink);
    const fmi2Status status = lib->DeSerializeFMUstate(c, (const fmi2Byte *)blob, n, &state);
    fuzz_check("fmi2DeSerializeFMUstate", status, &sink);
    if (status == fmi2OK) {
        if (!state) fuzz_fail("fmi2DeSerializeFMUstate returned fmi2OK and no state");
        log_sink_clear(&sink);
        const fmi2Status set = lib->SetFMUstate(c, state);
        fuzz_check("fmi2SetFMUstate", set, &sink);
        if (set != fmi2OK) fuzz_fail("an accepted blob was refused by fmi2SetFMUstate: %s", sink.last);
        fmi2FMUstate again = NULL;
        size_t again_size = 0;
        fuzz_check("fmi2GetFMUstate (restored)", lib->GetFMUstate(c, &again), &sink);
        fuzz_check("fmi2SerializedFMUstateSize", lib->SerializedFMUstateSize(c, again, &again_size), &sink);
        if (again_size != n) fuzz_fail("the restored state serializes to %zu bytes, not %zu", again_size, n);
        uint8_t *round = malloc(n);
        fuzz_check("fmi2SerializeFMUstate", lib->SerializeFMUstate(c, again, (fmi2Byte *)round, n), &sink);
        int32_t defined_in, defined_out;
        memcpy(&defined_in, blob + BLOB_STOP_DEFINED, 4);
        memcpy(&defined_out, round + BLOB_STOP_DEFINED, 4);
        if (memcmp(round + BLOB_HEADER, blob + BLOB_HEADER, n - BLOB_HEADER) != 0 ||
            memcmp(round + BLOB_TIME, blob + BLOB_TIME, 8) != 0 ||
            memcmp(round + BLOB_STOP_TIME, blob + BLOB_STOP_TIME, 8) != 0 ||
            memcmp(round + BLOB_STATE, blob + BLOB_STATE, 4) != 0 || (defined_in != 0) != (defined_out != 0)) {
            fuzz_fail("deserialize -> set -> get -> serialize does not give the state back");
        }
        free(round);
        fuzz_check("fmi2FreeFMUstate (restored)", lib->FreeFMUstate(c, &again), &sink);
        exercise(f, c, &sink);
        log_sink_clear(&sink);
        fuzz_check("fmi2FreeFMUstate", lib->FreeFMUstate(c, &state), &sink);
    } else if (state) {
        fuzz_fail("fmi2DeSerializeFMUstate refused the blob but returned a state");
    }
    free(blob);
    lib->FreeInstance(c);
    return 0;
}

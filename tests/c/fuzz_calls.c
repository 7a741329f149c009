/* libFuzzer target: arbitrary sequences of FMI calls with arbitrary values
 * (docs/ROBUSTNESS.md, part 7).
 *
 * Input: byte 0 = setup (bit 0 the FMU: 0 SpacecraftPlant, 1
 * AttitudeController; bits 1-2 the callbacks: a recording logger, a NULL
 * logger, or a logger with a NULL componentEnvironment; bit 3 loggingOn),
 * then up to 200 operations, each an opcode byte and its operands (value
 * references, Reals from a table of interesting values or raw bits,
 * integers, FMU-state slots), see `enum op`.
 *
 * Invariants (abort = a crash report): every status is a valid fmi2Status
 * other than fmi2Pending, and with the recording logger every non-OK status
 * comes with a message at least as severe logged during that call. With
 * FUZZ_STRICT_FINITE=1 also: outputs read with fmi2OK are finite.
 *
 * A step of the plant needing more than 2e4 internal steps is skipped (the
 * harness tracks internalStep): legal but slow, it would only find timeouts. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_common.h"

enum op {
    OP_SET_REAL, OP_SET_INTEGER, OP_SET_BOOLEAN, OP_GET_REAL, OP_GET_INTEGER, OP_GET_BOOLEAN, OP_SETUP, OP_ENTER,
    OP_EXIT, OP_STEP, OP_STEP_AT, OP_TERMINATE, OP_RESET, OP_GET_STATE, OP_SET_STATE, OP_FREE_STATE, OP_SERIALIZE,
    OP_DESERIALIZE, OP_STATUS, OP_DEBUG_LOGGING, OP_UNSUPPORTED, OP_SET_MANY, OP_GET_STRING, OP_REINSTANTIATE,
    OP_INITIALIZE, OP_COUNT
};

enum { SLOTS = 4, MAX_OPS = 200 };

typedef struct {
    const fuzz_fmu *f;
    fmi2Component c;
    const fmi2CallbackFunctions *callbacks;
    log_sink *sink;         /* NULL when the logger does not record */
    bool logging_on;
    fmi2FMUstate slots[SLOTS];
    double slot_internal_step[SLOTS];
    double internal_step;   /* the plant's current internalStep as set through this harness */
    double time;            /* the FMU's time as far as the harness knows it */
    uint8_t *blob;
    size_t blob_size;
    double blob_internal_step;
    bool strict_finite;
} session;

static void begin_call(session *s)
{
    if (s->sink) log_sink_clear(s->sink);
}

static void check(session *s, const char *call, fmi2Status status)
{
    fuzz_check(call, status, s->sink);
}

static unsigned pick_vr(session *s, byte_reader *r)
{
    const uint8_t choice = take_u8(r);
    if (choice == 0xff) return take_u32(r);
    return s->f->lib.vars[choice % s->f->lib.n_vars].vr;
}

static void instantiate(session *s)
{
    s->c = fmu_instantiate(&s->f->lib, "fuzz", s->callbacks, s->logging_on);
    if (!s->c) fuzz_fail("fmi2Instantiate failed");
    s->internal_step = s->f->default_internal_step;
    s->time = 0.0;
}

static void free_instance(session *s)
{
    s->f->lib.FreeInstance(s->c); /* frees the live states too */
    s->c = NULL;
    memset(s->slots, 0, sizeof s->slots);
}

static void step(session *s, double t, double h)
{
    const fmu_lib *lib = &s->f->lib;
    if (s->f->view.kind == MODEL_PLANT && isfinite(h) && h > 0.0 && !(h / fabs(s->internal_step) <= 2e4)) return;
    begin_call(s);
    const fmi2Status status = lib->DoStep(s->c, t, h, fmi2False);
    check(s, "fmi2DoStep", status);
    if (status <= fmi2Warning) s->time = t + h;
}

static void get_reals(session *s)
{
    const fuzz_fmu *f = s->f;
    static double values[FMU_MAX_VARIABLES];
    begin_call(s);
    const fmi2Status status = f->lib.GetReal(s->c, f->real_vrs, f->n_real, values);
    check(s, "fmi2GetReal(all)", status);
    if (s->strict_finite && status == fmi2OK) {
        for (size_t i = 0; i < f->n_real; i++) {
            if (!isfinite(values[i])) fuzz_fail("fmi2GetReal returned fmi2OK and a non-finite value (vr %u)", f->real_vrs[i]);
        }
    }
}

static void operation(session *s, byte_reader *r)
{
    const fuzz_fmu *f = s->f;
    const fmu_lib *lib = &f->lib;
    const uint8_t op = take_u8(r) % OP_COUNT;
    fmi2Status status;
    switch (op) {
    case OP_SET_REAL: {
        const unsigned vr = pick_vr(s, r);
        const double value = take_real(r);
        begin_call(s);
        status = lib->SetReal(s->c, &vr, 1, &value);
        check(s, "fmi2SetReal", status);
        if (status == fmi2OK && vr == f->internal_step_vr) s->internal_step = value;
        break;
    }
    case OP_SET_INTEGER: {
        const unsigned vr = pick_vr(s, r);
        const fmi2Integer value = take_integer(r);
        begin_call(s);
        check(s, "fmi2SetInteger", lib->SetInteger(s->c, &vr, 1, &value));
        break;
    }
    case OP_SET_BOOLEAN: {
        const unsigned vr = pick_vr(s, r);
        const fmi2Boolean value = (fmi2Boolean)take_integer(r);
        begin_call(s);
        check(s, "fmi2SetBoolean", lib->SetBoolean(s->c, &vr, 1, &value));
        break;
    }
    case OP_SET_MANY: {
        /* several Reals at once, one of them possibly refused: all or nothing */
        unsigned vrs[4];
        double values[4];
        const size_t n = take_u8(r) % 5;
        for (size_t i = 0; i < n; i++) {
            vrs[i] = pick_vr(s, r);
            values[i] = take_real(r);
        }
        begin_call(s);
        status = lib->SetReal(s->c, vrs, n, values);
        check(s, "fmi2SetReal(several)", status);
        for (size_t i = 0; status == fmi2OK && i < n; i++) {
            if (vrs[i] == f->internal_step_vr) s->internal_step = values[i];
        }
        break;
    }
    case OP_GET_REAL:
        get_reals(s);
        break;
    case OP_GET_INTEGER: {
        static fmi2Integer values[FMU_MAX_VARIABLES];
        begin_call(s);
        check(s, "fmi2GetInteger(all)", lib->GetInteger(s->c, f->integer_vrs, f->n_integer, values));
        break;
    }
    case OP_GET_BOOLEAN: {
        static fmi2Boolean values[FMU_MAX_VARIABLES];
        begin_call(s);
        check(s, "fmi2GetBoolean(all)", lib->GetBoolean(s->c, f->boolean_vrs, f->n_boolean, values));
        break;
    }
    case OP_GET_STRING: {
        const unsigned vr = pick_vr(s, r);
        fmi2String value = NULL;
        const size_t n = take_u8(r) & 1;
        begin_call(s);
        check(s, "fmi2GetString", lib->GetString(s->c, &vr, n, &value));
        begin_call(s);
        check(s, "fmi2SetString", lib->SetString(s->c, &vr, n, &value));
        break;
    }
    case OP_SETUP: {
        const uint8_t bits = take_u8(r);
        const double tolerance = take_real(r), start = take_real(r), stop = take_real(r);
        begin_call(s);
        status = lib->SetupExperiment(s->c, bits & 1, tolerance, start, (bits >> 1) & 1, stop);
        check(s, "fmi2SetupExperiment", status);
        if (status == fmi2OK) s->time = start;
        break;
    }
    case OP_INITIALIZE:
        begin_call(s);
        check(s, "fmi2SetupExperiment", lib->SetupExperiment(s->c, fmi2False, 0.0, 0.0, fmi2False, 0.0));
        begin_call(s);
        check(s, "fmi2EnterInitializationMode", lib->EnterInitializationMode(s->c));
        begin_call(s);
        status = lib->ExitInitializationMode(s->c);
        check(s, "fmi2ExitInitializationMode", status);
        break;
    case OP_ENTER:
        begin_call(s);
        check(s, "fmi2EnterInitializationMode", lib->EnterInitializationMode(s->c));
        break;
    case OP_EXIT:
        begin_call(s);
        check(s, "fmi2ExitInitializationMode", lib->ExitInitializationMode(s->c));
        break;
    case OP_STEP: {
        static const double steps[] = {0.01, 0.1, 1.0, 0.001, 5.0};
        step(s, s->time, steps[take_u8(r) % 5]);
        break;
    }
    case OP_STEP_AT: {
        const double t = take_real(r), h = take_real(r);
        step(s, (take_u8(r) & 1) ? s->time : t, h);
        break;
    }
    case OP_TERMINATE:
        begin_call(s);
        check(s, "fmi2Terminate", lib->Terminate(s->c));
        break;
    case OP_RESET:
        begin_call(s);
        status = lib->Reset(s->c);
        check(s, "fmi2Reset", status);
        if (status == fmi2OK) {
            s->internal_step = f->default_internal_step;
            s->time = 0.0;
        }
        break;
    case OP_GET_STATE: {
        const unsigned k = take_u8(r) % SLOTS;
        begin_call(s);
        status = lib->GetFMUstate(s->c, &s->slots[k]);
        check(s, "fmi2GetFMUstate", status);
        if (status == fmi2OK) s->slot_internal_step[k] = s->internal_step;
        break;
    }
    case OP_SET_STATE: {
        const unsigned k = take_u8(r) % SLOTS;
        begin_call(s);
        status = lib->SetFMUstate(s->c, s->slots[k]);
        check(s, "fmi2SetFMUstate", status);
        if (status == fmi2OK) s->internal_step = s->slot_internal_step[k];
        break;
    }
    case OP_FREE_STATE: {
        const unsigned k = take_u8(r) % SLOTS;
        begin_call(s);
        check(s, "fmi2FreeFMUstate", lib->FreeFMUstate(s->c, &s->slots[k]));
        break;
    }
    case OP_SERIALIZE: {
        const unsigned k = take_u8(r) % SLOTS;
        size_t size = 0;
        begin_call(s);
        status = lib->SerializedFMUstateSize(s->c, s->slots[k], &size);
        check(s, "fmi2SerializedFMUstateSize", status);
        if (status != fmi2OK || size > (1u << 20)) break;
        free(s->blob);
        s->blob = malloc(size ? size : 1);
        s->blob_size = size;
        begin_call(s);
        status = lib->SerializeFMUstate(s->c, s->slots[k], (fmi2Byte *)s->blob, size);
        check(s, "fmi2SerializeFMUstate", status);
        s->blob_internal_step = s->slot_internal_step[k];
        break;
    }
    case OP_DESERIALIZE: {
        const unsigned k = take_u8(r) % SLOTS;
        const uint8_t flip = take_u8(r);
        const size_t at = take_u8(r);
        if (!s->blob) break;
        uint8_t *copy = malloc(s->blob_size + 1);
        memcpy(copy, s->blob, s->blob_size);
        size_t size = s->blob_size;
        if (flip & 0x80) size = at % (s->blob_size + 1); /* truncated */
        else if (flip && s->blob_size) copy[(at * 7) % s->blob_size] ^= flip; /* corrupted */
        begin_call(s);
        status = lib->DeSerializeFMUstate(s->c, (fmi2Byte *)copy, size, &s->slots[k]);
        check(s, "fmi2DeSerializeFMUstate", status);
        if (status == fmi2OK) s->slot_internal_step[k] = s->blob_internal_step;
        free(copy);
        break;
    }
    case OP_STATUS: {
        const fmi2StatusKind kind = (fmi2StatusKind)(take_u8(r) % 5);
        fmi2Status value_status;
        fmi2Real real;
        fmi2Integer integer;
        fmi2Boolean boolean;
        fmi2String string;
        begin_call(s);
        check(s, "fmi2GetStatus", lib->GetStatus(s->c, kind, &value_status));
        begin_call(s);
        status = lib->GetRealStatus(s->c, kind, &real);
        check(s, "fmi2GetRealStatus", status);
        if (status == fmi2OK && kind == fmi2LastSuccessfulTime) s->time = real;
        begin_call(s);
        check(s, "fmi2GetIntegerStatus", lib->GetIntegerStatus(s->c, kind, &integer));
        begin_call(s);
        check(s, "fmi2GetBooleanStatus", lib->GetBooleanStatus(s->c, kind, &boolean));
        begin_call(s);
        check(s, "fmi2GetStringStatus", lib->GetStringStatus(s->c, kind, &string));
        break;
    }
    case OP_DEBUG_LOGGING: {
        static const fmi2String names[] = {"logStatusWarning", "logStatusDiscard", "logStatusError", "logDebug",
                                           "unknown", NULL};
        const uint8_t bits = take_u8(r);
        fmi2String categories[3];
        const size_t n = (bits >> 1) % 4;
        for (size_t i = 0; i < n; i++) categories[i] = names[take_u8(r) % 6];
        begin_call(s);
        check(s, "fmi2SetDebugLogging", lib->SetDebugLogging(s->c, bits & 1, n, n ? categories : NULL));
        break;
    }
    case OP_UNSUPPORTED: {
        const unsigned vr = pick_vr(s, r);
        const fmi2Integer order = 1;
        fmi2Real value = 0.0, seed = 1.0;
        switch (take_u8(r) % 4) {
        case 0:
            begin_call(s);
            check(s, "fmi2GetDirectionalDerivative", lib->GetDirectionalDerivative(s->c, &vr, 1, &vr, 1, &seed, &value));
            break;
        case 1:
            begin_call(s);
            check(s, "fmi2SetRealInputDerivatives", lib->SetRealInputDerivatives(s->c, &vr, 1, &order, &value));
            break;
        case 2:
            begin_call(s);
            check(s, "fmi2GetRealOutputDerivatives", lib->GetRealOutputDerivatives(s->c, &vr, 1, &order, &value));
            break;
        default:
            begin_call(s);
            check(s, "fmi2CancelStep", lib->CancelStep(s->c));
            break;
        }
        break;
    }
    case OP_REINSTANTIATE:
        free_instance(s);
        instantiate(s);
        break;
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1) return 0;
    byte_reader r = {data, size, 0};
    const uint8_t setup = take_u8(&r);
    log_sink sink = {0};
    log_sink_clear(&sink);
    const int mode = (setup >> 1) & 3;
    fmi2CallbackFunctions recording = log_sink_callbacks(&sink);
    fmi2CallbackFunctions silent = {.logger = NULL, .componentEnvironment = &sink};
    fmi2CallbackFunctions anonymous = {.logger = log_sink_logger, .componentEnvironment = NULL};
    session s = {
        .f = &fuzz_fmus()[setup & 1],
        .callbacks = mode == 1 ? &silent : mode == 2 ? &anonymous : &recording,
        .sink = mode == 1 || mode == 2 ? NULL : &sink,
        .logging_on = (setup >> 3) & 1,
        .strict_finite = getenv("FUZZ_STRICT_FINITE") && !strcmp(getenv("FUZZ_STRICT_FINITE"), "1"),
    };
    instantiate(&s);
    for (int i = 0; i < MAX_OPS && r.at < r.size; i++) operation(&s, &r);
    free_instance(&s);
    free(s.blob);
    return 0;
}

#include "fuzz_common.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef PLANT_FMU_FOLDER
#define PLANT_FMU_FOLDER "SpacecraftPlant/fmu"
#endif
#ifndef CONTROLLER_FMU_FOLDER
#define CONTROLLER_FMU_FOLDER "AttitudeController/fmu"
#endif
#ifndef LOOP_FMU_FOLDER
#define LOOP_FMU_FOLDER "AttitudeLoop/fmu"
#endif

static void load(fuzz_fmu *f, const char *variable, const char *fallback)
{
    const char *folder = getenv(variable) ? getenv(variable) : fallback;
    if (!fmu_load(&f->lib, folder) || !view_init(&f->view, &f->lib)) {
        fprintf(stderr, "fuzz: cannot load the FMU in %s (set %s)\n", folder, variable);
        exit(2);
    }
    for (size_t i = 0; i < f->lib.n_vars; i++) {
        const fmu_var *v = &f->lib.vars[i];
        if (v->type == 'R') f->real_vrs[f->n_real++] = v->vr;
        if (v->type == 'I' || v->type == 'E') f->integer_vrs[f->n_integer++] = v->vr;
        if (v->type == 'B') f->boolean_vrs[f->n_boolean++] = v->vr;
    }
    const fmu_var *step = fmu_find(&f->lib, f->view.kind == MODEL_LOOP ? "plant.internalStep" : "internalStep");
    f->default_internal_step = step ? step->start : 0.0;
    f->internal_step_vr = step ? step->vr : ~0u;
    const fmu_var *loop_step = fmu_find(&f->lib, "loopStep");
    f->loop_step_vr = loop_step ? loop_step->vr : ~0u;
}

fuzz_fmu *fuzz_fmus(void)
{
    static fuzz_fmu fmus[FUZZ_FMU_COUNT];
    static int loaded = 0;
    if (!loaded) {
        load(&fmus[FUZZ_PLANT], "FUZZ_PLANT_FMU", PLANT_FMU_FOLDER);
        load(&fmus[FUZZ_CONTROLLER], "FUZZ_CONTROLLER_FMU", CONTROLLER_FMU_FOLDER);
        load(&fmus[FUZZ_LOOP], "FUZZ_LOOP_FMU", LOOP_FMU_FOLDER);
        loaded = 1;
    }
    return fmus;
}

uint8_t take_u8(byte_reader *r)
{
    return r->at < r->size ? r->data[r->at++] : 0;
}

uint32_t take_u32(byte_reader *r)
{
    uint32_t value = 0;
    for (int i = 0; i < 4; i++) value = value << 8 | take_u8(r);
    return value;
}

double take_real(byte_reader *r)
{
    static const double interesting[] = {
        0.0, -0.0, 1.0, -1.0, 0.5, 2.0, 1e-3, 1e-6, 0.01, 0.1, 10.0, 100.0, 1e3, 1e6, 1e300, -1e300,
        1.5707963267948966, -1.5707963267948966, 1.5533430342749532, 1.56, 3.141592653589793, 6.283185307179586,
        4.9406564584124654e-324, 2.2250738585072014e-308, 1.7976931348623157e308, NAN, INFINITY, -INFINITY,
        3.986004e14, 6.878137e6, 0.999, 1.001,
    };
    const uint8_t choice = take_u8(r);
    if (choice < 0xc0) return interesting[choice % (sizeof interesting / sizeof interesting[0])];
    double value;
    uint64_t bits = (uint64_t)take_u32(r) << 32 | take_u32(r);
    memcpy(&value, &bits, sizeof value);
    return value;
}

int32_t take_integer(byte_reader *r)
{
    static const int32_t interesting[] = {0, 1, 2, 3, 4, 5, -1, 2147483647, -2147483647 - 1, 255};
    const uint8_t choice = take_u8(r);
    if (choice < 0xc0) return interesting[choice % (sizeof interesting / sizeof interesting[0])];
    return (int32_t)take_u32(r);
}

void fuzz_fail(const char *format, ...)
{
    va_list args;
    va_start(args, format);
    fprintf(stderr, "fuzz invariant violated: ");
    vfprintf(stderr, format, args);
    fprintf(stderr, "\n");
    va_end(args);
    abort();
}

void fuzz_check(const char *call, fmi2Status status, const log_sink *sink)
{
    if ((unsigned)status > fmi2Pending) fuzz_fail("%s returned %d, not an fmi2Status", call, (int)status);
    if (status == fmi2Pending) fuzz_fail("%s returned fmi2Pending (no asynchronous steps)", call);
    if (sink && status != fmi2OK && sink->worst < status) {
        fuzz_fail("%s returned %s but logged nothing that severe (worst %s)", call, fmu_status_name(status),
                  fmu_status_name(sink->worst));
    }
}

int blob_checksum(const uint8_t *blob, size_t size, uint64_t *checksum)
{
    if (size < BLOB_HEADER) return 0;
    uint32_t data_size;
    memcpy(&data_size, blob + BLOB_DATA_SIZE, sizeof data_size);
    if ((size_t)data_size > size - BLOB_HEADER) return 0;
    uint64_t hash = 14695981039346656037ull;
    for (size_t i = 0; i < data_size; i++) hash = (hash ^ blob[BLOB_HEADER + i]) * 1099511628211ull;
    for (size_t i = 0; i < BLOB_CHECKSUM; i++) hash = (hash ^ blob[i]) * 1099511628211ull;
    *checksum = hash;
    return 1;
}

/* Load the FMUs before fuzzing starts, so that libFuzzer registers the
 * coverage counters of their binaries with those of the target. */
int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    fuzz_fmus();
    return 0;
}

/* Shared parts of the libFuzzer targets (docs/ROBUSTNESS.md, part 7). */
#ifndef FUZZ_COMMON_H
#define FUZZ_COMMON_H

#include <stddef.h>
#include <stdint.h>

#include "scenario.h"

typedef struct {
    fmu_lib lib;
    model_view view;
    unsigned real_vrs[FMU_MAX_VARIABLES], integer_vrs[FMU_MAX_VARIABLES], boolean_vrs[FMU_MAX_VARIABLES];
    size_t n_real, n_integer, n_boolean;
    double default_internal_step; /* s; 0 for the controller */
    unsigned internal_step_vr;
} fuzz_fmu;

/* The two FMUs, loaded on first use from $FUZZ_PLANT_FMU and
 * $FUZZ_CONTROLLER_FMU or the build's staged folders. [0] plant, [1] controller. */
fuzz_fmu *fuzz_fmus(void);

typedef struct {
    const uint8_t *data;
    size_t size, at;
} byte_reader;

uint8_t take_u8(byte_reader *r);
uint32_t take_u32(byte_reader *r);
/* A Real: one of a table of interesting values, or 8 raw bytes. */
double take_real(byte_reader *r);
int32_t take_integer(byte_reader *r);

/* Aborts (a crash for libFuzzer) with a message. */
void fuzz_fail(const char *format, ...) __attribute__((format(printf, 1, 2), noreturn));

/* Aborts unless `status` is a valid fmi2Status and, when a sink is given and
 * the status is not fmi2OK, the call logged a message at least as severe. */
void fuzz_check(const char *call, fmi2Status status, const log_sink *sink);

/* Layout of the serialized state written by src/fmu/state_blob.c (format 1):
 * what the targets need to repair a blob so that the fuzzer gets past the
 * integrity checks and into the contents. */
enum {
    BLOB_MAGIC = 0, BLOB_VERSION = 8, BLOB_DATA_SIZE = 12, BLOB_GUID = 16, BLOB_GUID_CAPACITY = 64,
    BLOB_TIME = 80, BLOB_STOP_TIME = 88, BLOB_STATE = 96, BLOB_STOP_DEFINED = 100, BLOB_CHECKSUM = 104,
    BLOB_HEADER = 112
};
/* The FNV-1a checksum of a blob of `size` bytes as the FMU computes it; false when it cannot be computed. */
int blob_checksum(const uint8_t *blob, size_t size, uint64_t *checksum);

#endif

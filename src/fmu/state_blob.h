/* FMU state as one block, the same for every FMI edition: a header (format,
 * model GUID, time, state-machine state, checksum) followed by a copy of the
 * model's plain data. The serialized form is the same block, so a blob is
 * refused when its size, format version, GUID, state or checksum is not this
 * FMU's. The instance keeps a list of the blocks it handed out: a pointer not
 * on it (freed already, or from elsewhere) is refused. Every refusal is
 * logged and moves the instance to the error state. */
#ifndef STATE_BLOB_H
#define STATE_BLOB_H

#include "instance.h"

/* Bytes of a block of this instance. */
size_t blob_size(const fmu_instance *instance);

/* Saves the instance into *slot: a block of this instance to reuse, or NULL for a new one. */
bool blob_get(fmu_instance *instance, void **slot, const char *function);

/* Puts the instance back to the block `state`, one of its own. */
bool blob_set(fmu_instance *instance, const void *state, const char *function);

/* Frees *slot (NULL: nothing) and sets it to NULL. */
bool blob_free(fmu_instance *instance, void **slot, const char *function);

/* *size = blob_size, when state is a live block of this instance. */
bool blob_serialized_size(fmu_instance *instance, const void *state, size_t *size, const char *function);

/* Copies the live block `state` into bytes[size], size being blob_size. */
bool blob_serialize(fmu_instance *instance, const void *state, void *bytes, size_t size, const char *function);

/* A block in *slot (as blob_get) from a serialized one, after checking it. */
bool blob_deserialize(fmu_instance *instance, const void *bytes, size_t size, void **slot, const char *function);

/* False, after logging, unless state is a live block of this instance. */
bool blob_owned(fmu_instance *instance, const void *state, const char *function);

#endif

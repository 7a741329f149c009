/* FMU state blocks (state_blob.h): capture, restore, serialization checks. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "state_blob.h"

enum { STATE_FORMAT_VERSION = 1, GUID_CAPACITY = 64 };
static const char STATE_MAGIC[8] = {'A', 'T', 'T', 'F', 'M', 'U', 'S', 'T'};

typedef struct {
    char magic[8];
    uint32_t version;
    uint32_t data_size;
    char guid[GUID_CAPACITY];
    double time;
    double stop_time;
    int32_t state;
    int32_t stop_time_defined;
    uint64_t checksum; /* FNV-1a of everything after this field */
} state_header;

size_t blob_size(const fmu_instance *instance)
{
    return sizeof(state_header) + instance->model->info->data_size;
}

static uint64_t checksum_of(const state_header *header)
{
    const unsigned char *bytes = (const unsigned char *)(header + 1);
    uint64_t hash = 14695981039346656037ull;
    for (size_t i = 0; i < header->data_size; i++) {
        hash = (hash ^ bytes[i]) * 1099511628211ull;
    }
    const unsigned char *fields = (const unsigned char *)header;
    for (size_t i = 0; i < offsetof(state_header, checksum); i++) {
        hash = (hash ^ fields[i]) * 1099511628211ull;
    }
    return hash;
}

static void capture(const fmu_instance *instance, state_header *header)
{
    memset(header, 0, sizeof *header);
    memcpy(header->magic, STATE_MAGIC, sizeof STATE_MAGIC);
    header->version = STATE_FORMAT_VERSION;
    header->data_size = (uint32_t)instance->model->info->data_size;
    strncpy(header->guid, instance->model->info->guid, GUID_CAPACITY - 1);
    header->time = instance->time;
    header->stop_time = instance->stop_time;
    header->state = (int32_t)instance->state;
    header->stop_time_defined = instance->stop_time_defined;
    memcpy(header + 1, instance->data, header->data_size);
    header->checksum = checksum_of(header);
}

static bool owned(const fmu_instance *instance, const void *state)
{
    for (size_t i = 0; i < instance->n_saved_states; i++) {
        if (instance->saved_states[i] == state) return true;
    }
    return false;
}

static bool refuse(fmu_instance *instance, const char *function, const char *why)
{
    instance_log(instance, FMU_ERROR, "%s: %s", function, why);
    instance_status(instance, FMU_ERROR);
    return false;
}

bool blob_owned(fmu_instance *instance, const void *state, const char *function)
{
    if (state && owned(instance, state)) return true;
    return refuse(instance, function, "FMUstate is not a live state of this instance (freed already, or from elsewhere)");
}

/* *slot: a state of this instance to reuse, or NULL for a new one. */
static state_header *obtain(fmu_instance *instance, void **slot, const char *function)
{
    if (!slot) {
        refuse(instance, function, "FMUstate is NULL");
        return NULL;
    }
    if (*slot) return blob_owned(instance, *slot, function) ? *slot : NULL;
    if (instance->n_saved_states == instance->saved_states_capacity) {
        const size_t capacity = instance->saved_states_capacity ? 2 * instance->saved_states_capacity : 4;
        void **grown = realloc(instance->saved_states, capacity * sizeof *grown);
        if (!grown) {
            refuse(instance, function, "out of memory");
            return NULL;
        }
        instance->saved_states = grown;
        instance->saved_states_capacity = capacity;
    }
    state_header *header = malloc(blob_size(instance));
    if (!header) {
        refuse(instance, function, "out of memory");
        return NULL;
    }
    instance->saved_states[instance->n_saved_states++] = header;
    *slot = header;
    return header;
}

bool blob_get(fmu_instance *instance, void **slot, const char *function)
{
    state_header *header = obtain(instance, slot, function);
    if (!header) return false;
    capture(instance, header);
    return true;
}

bool blob_set(fmu_instance *instance, const void *state, const char *function)
{
    if (!blob_owned(instance, state, function)) return false;
    const state_header *header = state;
    memcpy(instance->data, header + 1, header->data_size);
    instance->time = header->time;
    instance->stop_time = header->stop_time;
    instance->stop_time_defined = header->stop_time_defined;
    instance->state = (instance_state)header->state;
    instance_touch(instance);
    return true;
}

bool blob_free(fmu_instance *instance, void **slot, const char *function)
{
    if (!slot) return refuse(instance, function, "FMUstate is NULL");
    if (!*slot) return true;
    if (!blob_owned(instance, *slot, function)) return false;
    for (size_t i = 0; i < instance->n_saved_states; i++) {
        if (instance->saved_states[i] == *slot) {
            instance->saved_states[i] = instance->saved_states[--instance->n_saved_states];
            break;
        }
    }
    free(*slot);
    *slot = NULL;
    return true;
}

bool blob_serialized_size(fmu_instance *instance, const void *state, size_t *size, const char *function)
{
    if (!blob_owned(instance, state, function) || instance_null_argument(instance, size, function, "size")) {
        return false;
    }
    *size = blob_size(instance);
    return true;
}

bool blob_serialize(fmu_instance *instance, const void *state, void *bytes, size_t size, const char *function)
{
    if (!blob_owned(instance, state, function)) return false;
    if (!bytes || size != blob_size(instance)) {
        instance_log(instance, FMU_ERROR, "%s: serializedState is %s and size = %zu: need a buffer of the serialized "
                     "state size, %zu bytes", function, bytes ? "given" : "NULL", size, blob_size(instance));
        instance_status(instance, FMU_ERROR);
        return false;
    }
    memcpy(bytes, state, size);
    return true;
}

/* The states an instance of this interface can be in with a saved state
 * (its steps never run asynchronously). */
static unsigned restorable_states(const fmu_instance *instance)
{
    const unsigned states = instance->interface == FMU_MODEL_EXCHANGE ? MODEL_EXCHANGE_STATES : CO_SIMULATION_STATES;
    return states & ~(unsigned)(STATE_STEP_IN_PROGRESS | STATE_STEP_CANCELED);
}

static bool blob_valid(fmu_instance *instance, const unsigned char *bytes, size_t size, const char *function)
{
    if (!bytes) return refuse(instance, function, "serializedState is NULL");
    if (size != blob_size(instance)) return refuse(instance, function, "the blob has the wrong size for this FMU");
    state_header header;
    memcpy(&header, bytes, sizeof header);
    if (memcmp(header.magic, STATE_MAGIC, sizeof STATE_MAGIC) != 0) {
        return refuse(instance, function, "the blob is not a serialized FMU state of this project");
    }
    if (header.version != STATE_FORMAT_VERSION) return refuse(instance, function, "unsupported state format version");
    if (strncmp(header.guid, instance->model->info->guid, GUID_CAPACITY) != 0 ||
        header.data_size != instance->model->info->data_size) {
        return refuse(instance, function, "the blob is a state of another model (GUID differs)");
    }
    /* one state bit, of a state this instance's interface can be in */
    if (!(header.state & (int32_t)restorable_states(instance)) || (header.state & (header.state - 1))) {
        return refuse(instance, function, "the blob holds no valid state-machine state for this interface");
    }
    /* the checksum is computed over the aligned copy */
    state_header *copy = malloc(size);
    if (!copy) return refuse(instance, function, "out of memory");
    memcpy(copy, bytes, size);
    const bool intact = checksum_of(copy) == header.checksum;
    free(copy);
    if (!intact) return refuse(instance, function, "the blob is corrupted (checksum mismatch)");
    return true;
}

bool blob_deserialize(fmu_instance *instance, const void *bytes, size_t size, void **slot, const char *function)
{
    if (!blob_valid(instance, bytes, size, function)) return false;
    state_header *header = obtain(instance, slot, function);
    if (!header) return false;
    memcpy(header, bytes, size);
    return true;
}

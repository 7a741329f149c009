/* fmi3Get/Set/FreeFMUState and serialization on the state blocks of state_blob.c,
 * the same blocks as FMI 2.0's. */
#include "fmi3_layer.h"
#include "state_blob.h"

static fmi3Status outcome(bool ok)
{
    return ok ? fmi3OK : fmi3Error;
}

fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *FMUState)
{
    REQUIRE_STATE(FMI3_GET_FMU_STATE);
    return outcome(blob_get(INSTANCE, FMUState, NAME_OF(FMI3_GET_FMU_STATE)));
}

fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState FMUState)
{
    REQUIRE_STATE(FMI3_SET_FMU_STATE);
    return outcome(blob_set(INSTANCE, FMUState, NAME_OF(FMI3_SET_FMU_STATE)));
}

fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *FMUState)
{
    REQUIRE_STATE(FMI3_FREE_FMU_STATE);
    return outcome(blob_free(INSTANCE, FMUState, NAME_OF(FMI3_FREE_FMU_STATE)));
}

fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState FMUState, size_t *size)
{
    REQUIRE_STATE(FMI3_SERIALIZED_FMU_STATE_SIZE);
    return outcome(blob_serialized_size(INSTANCE, FMUState, size, NAME_OF(FMI3_SERIALIZED_FMU_STATE_SIZE)));
}

fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState FMUState, fmi3Byte serializedState[],
                                 size_t size)
{
    REQUIRE_STATE(FMI3_SERIALIZE_FMU_STATE);
    return outcome(blob_serialize(INSTANCE, FMUState, serializedState, size, NAME_OF(FMI3_SERIALIZE_FMU_STATE)));
}

fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte serializedState[], size_t size,
                                   fmi3FMUState *FMUState)
{
    REQUIRE_STATE(FMI3_DESERIALIZE_FMU_STATE);
    return outcome(blob_deserialize(INSTANCE, serializedState, size, FMUState, NAME_OF(FMI3_DESERIALIZE_FMU_STATE)));
}

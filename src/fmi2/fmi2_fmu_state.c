/* fmi2Get/Set/FreeFMUstate and serialization on the state blocks of state_blob.c. */
#include "fmi2_layer.h"
#include "state_blob.h"

static fmi2Status outcome(bool ok)
{
    return ok ? fmi2OK : fmi2Error;
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *FMUstate)
{
    REQUIRE_STATE(FMI2_GET_FMU_STATE);
    return outcome(blob_get(INSTANCE, FMUstate, "fmi2GetFMUstate"));
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate)
{
    REQUIRE_STATE(FMI2_SET_FMU_STATE);
    return outcome(blob_set(INSTANCE, FMUstate, "fmi2SetFMUstate"));
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *FMUstate)
{
    REQUIRE_STATE(FMI2_FREE_FMU_STATE);
    return outcome(blob_free(INSTANCE, FMUstate, "fmi2FreeFMUstate"));
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t *size)
{
    REQUIRE_STATE(FMI2_SERIALIZED_FMU_STATE_SIZE);
    return outcome(blob_serialized_size(INSTANCE, FMUstate, size, "fmi2SerializedFMUstateSize"));
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte serializedState[], size_t size)
{
    REQUIRE_STATE(FMI2_SERIALIZE_FMU_STATE);
    return outcome(blob_serialize(INSTANCE, FMUstate, serializedState, size, "fmi2SerializeFMUstate"));
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[], size_t size,
                                   fmi2FMUstate *FMUstate)
{
    REQUIRE_STATE(FMI2_DESERIALIZE_FMU_STATE);
    return outcome(blob_deserialize(INSTANCE, serializedState, size, FMUstate, "fmi2DeSerializeFMUstate"));
}

/* fmi2Get/Set for Real, Integer, Boolean and String on the table dispatch of variables.c. */
#include "fmi2_layer.h"
#include "variables.h"

/* the FMI 2.0 types are the core's int and unsigned */
FMU_STATIC_ASSERT(sizeof(fmi2Integer) == sizeof(int) && sizeof(fmi2Boolean) == sizeof(int) &&
                   sizeof(fmi2ValueReference) == sizeof(unsigned), fmi2_types_are_int_and_unsigned);

#define GET(FUNCTION, TYPE) \
    REQUIRE_STATE(FUNCTION); \
    return fmi2_status(variables_get(INSTANCE, vr, nvr, TYPE, value, NAME_OF(FUNCTION)))
#define SET(FUNCTION, TYPE) \
    REQUIRE_STATE(FUNCTION); \
    return fmi2_status(variables_set(INSTANCE, vr, nvr, TYPE, value, NAME_OF(FUNCTION)))

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[])
{
    GET(FMI2_GET_REAL, FMU_REAL);
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[])
{
    GET(FMI2_GET_INTEGER, FMU_INTEGER);
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[])
{
    GET(FMI2_GET_BOOLEAN, FMU_BOOLEAN);
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2String value[])
{
    REQUIRE_STATE(FMI2_GET_STRING);
    return fmi2_status(variables_refuse_strings(INSTANCE, vr, nvr, value, "fmi2GetString"));
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[])
{
    SET(FMI2_SET_REAL, FMU_REAL);
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[])
{
    SET(FMI2_SET_INTEGER, FMU_INTEGER);
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[])
{
    SET(FMI2_SET_BOOLEAN, FMU_BOOLEAN);
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[])
{
    REQUIRE_STATE(FMI2_SET_STRING);
    return fmi2_status(variables_refuse_strings(INSTANCE, vr, nvr, value, "fmi2SetString"));
}

/* fmi3Get/Set<Type> on the table dispatch of variables.c. A value reference
 * names a whole variable, scalar or array (arrays.h): nValues must be the
 * number of their elements together. Float64, Int32 and Boolean variables
 * are the table's Real, Integer and Boolean ones, Enumerations are read and
 * written as Int64; after the table come time and the event indicators
 * (fmi3_extra_variables.h), read only. A set call checks every value first and changes nothing when one is
 * refused. The table has no variable of the other types. */
#include <limits.h>
#include <stdint.h>

#include "arrays.h"
#include "continuous_states.h"
#include "fmi3_extra_variables.h"
#include "fmi3_layer.h"
#include "variables.h"

/* fmi3Int32 is the core's int */
FMU_STATIC_ASSERT(sizeof(fmi3Int32) == sizeof(int), fmi3_int32_is_int);

/* The FMI 3.0 types the table's variables have. */
typedef enum { FLOAT64, INT32, INT64, BOOLEAN } value_type;

static const char *const TYPE_NAMES[] = {"Float64", "Int32", "Enumeration (Int64)", "Boolean"};
/* the type of the table's variables of each, and the accessor variables.c reads them with */
static const fmu_type TABLE_TYPE[] = {FMU_REAL, FMU_INTEGER, FMU_ENUMERATION, FMU_BOOLEAN};
static const fmu_type ACCESSOR[] = {FMU_REAL, FMU_INTEGER, FMU_INTEGER, FMU_BOOLEAN};

/* Which of the variables beyond the table vr is, for a Float64 call. */
typedef enum { TABLE_VARIABLE, TIME, EVENT_INDICATORS } variable_kind;

static variable_kind kind_of(const fmu_model_info *info, value_type type, fmi3ValueReference vr)
{
    if (type != FLOAT64) return TABLE_VARIABLE;
    if (vr == fmi3_time_vr(info)) return TIME;
    if (info->n_event_indicators > 0 && vr == fmi3_event_indicators_vr(info)) return EVENT_INDICATORS;
    return TABLE_VARIABLE;
}

/* The number of values of vr, a variable of `type`; 0 after logging when it is none. */
static size_t values_of(fmu_instance *instance, fmi3ValueReference vr, value_type type, const char *function)
{
    const fmu_model_info *info = instance->model->info;
    switch (kind_of(info, type, vr)) {
    case TIME: return 1;
    case EVENT_INDICATORS: return info->n_event_indicators;
    case TABLE_VARIABLE: break;
    }
    const size_t length = array_length(info, vr);
    if (length > 0 && info->variables[vr].type == TABLE_TYPE[type]) return length;
    instance_log(instance, FMU_ERROR, "%s: value reference %u is not a%s %s variable of %s", function, vr,
                 type == INT32 || type == INT64 ? "n" : "", TYPE_NAMES[type], info->model_identifier);
    return 0;
}

/* False, after logging, unless the arguments are there and vrs[] names n_values values of `type`. */
static bool arguments_valid(fmu_instance *instance, const fmi3ValueReference vrs[], size_t nvr, value_type type,
                            const void *values, size_t n_values, const char *function)
{
    if (nvr > 0 && (!vrs || !values)) {
        instance_log(instance, FMU_ERROR, "%s: valueReferences[] or values[] is NULL", function);
        return false;
    }
    size_t total = 0;
    for (size_t i = 0; i < nvr; i++) {
        const size_t n = values_of(instance, vrs[i], type, function);
        if (n == 0) return false;
        total += n;
    }
    if (total == n_values) return true;
    instance_log(instance, FMU_ERROR, "%s: nValues = %zu, but the %zu value references name %zu values", function,
                 n_values, nvr, total);
    return false;
}

bool fmi3_float64_arguments_valid(fmu_instance *instance, const fmi3ValueReference vrs[], size_t nvr,
                                  const void *values, size_t n_values, const char *function)
{
    return arguments_valid(instance, vrs, nvr, FLOAT64, values, n_values, function);
}

static void indices_of(fmi3ValueReference vr, size_t n, unsigned indices[ARRAY_MAX_ELEMENTS])
{
    for (size_t k = 0; k < n; k++) indices[k] = vr + (unsigned)k;
}

static fmu_status get_values(fmu_instance *instance, const fmi3ValueReference vrs[], size_t nvr, value_type type,
                             void *values, size_t n_values, const char *function)
{
    if (!arguments_valid(instance, vrs, nvr, type, values, n_values, function)) {
        return instance_status(instance, FMU_ERROR);
    }
    const fmu_model_info *info = instance->model->info;
    fmu_status status = FMU_OK;
    for (size_t i = 0, offset = 0; i < nvr; i++) {
        const size_t n = values_of(instance, vrs[i], type, function);
        fmu_status got = FMU_OK;
        const variable_kind kind = kind_of(info, type, vrs[i]);
        if (kind == TIME) {
            ((double *)values)[offset] = instance->time;
        } else if (kind == EVENT_INDICATORS) {
            got = states_get_event_indicators(instance, (double *)values + offset, n, function);
        } else {
            unsigned indices[ARRAY_MAX_ELEMENTS];
            int integers[ARRAY_MAX_ELEMENTS];
            indices_of(vrs[i], n, indices);
            void *target = type == FLOAT64 ? (void *)((double *)values + offset)
                           : type == INT32 ? (void *)((int *)values + offset)
                                           : (void *)integers;
            got = variables_get(instance, indices, n, ACCESSOR[type], target, function);
            for (size_t k = 0; k < n && type == INT64; k++) ((fmi3Int64 *)values)[offset + k] = integers[k];
            for (size_t k = 0; k < n && type == BOOLEAN; k++) ((fmi3Boolean *)values)[offset + k] = integers[k] != 0;
        }
        if (got > FMU_WARNING) return got;
        if (got > status) status = got;
        offset += n;
    }
    return status;
}

/* The values of one variable as variables.c takes them: doubles and Int32 as
 * they are, Booleans and Int64 into integers[]; NULL after logging when an
 * Int64 is no int. */
static const void *table_values(fmu_instance *instance, fmi3ValueReference vr, size_t n, value_type type,
                                const void *values, size_t offset, int integers[ARRAY_MAX_ELEMENTS],
                                const char *function)
{
    if (type == FLOAT64) return (const double *)values + offset;
    if (type == INT32) return (const int *)values + offset;
    for (size_t k = 0; k < n; k++) {
        if (type == BOOLEAN) {
            integers[k] = ((const fmi3Boolean *)values)[offset + k] ? 1 : 0;
            continue;
        }
        const fmi3Int64 value = ((const fmi3Int64 *)values)[offset + k];
        if (value < INT_MIN || value > INT_MAX) {
            const fmu_variable *v = &instance->model->info->variables[vr + k];
            instance_log(instance, FMU_ERROR, "%s: %s = %lld is not a value of %s (1..%zu)", function, v->name,
                         (long long)value, v->enum_type->name, v->enum_type->n_items);
            return NULL;
        }
        integers[k] = (int)value;
    }
    return integers;
}

static fmu_status set_values(fmu_instance *instance, const fmi3ValueReference vrs[], size_t nvr, value_type type,
                             const void *values, size_t n_values, const char *function)
{
    if (!arguments_valid(instance, vrs, nvr, type, values, n_values, function)) {
        return instance_status(instance, FMU_ERROR);
    }
    const fmu_model_info *info = instance->model->info;
    /* check every value, then store them all */
    for (int store = 0; store <= 1; store++) {
        for (size_t i = 0, offset = 0; i < nvr; i++) {
            const size_t n = values_of(instance, vrs[i], type, function);
            if (kind_of(info, type, vrs[i]) != TABLE_VARIABLE) {
                instance_log(instance, FMU_ERROR, "%s: value reference %u (time or the event indicators) cannot "
                             "be set", function, vrs[i]);
                return instance_status(instance, FMU_ERROR);
            }
            unsigned indices[ARRAY_MAX_ELEMENTS];
            int integers[ARRAY_MAX_ELEMENTS];
            indices_of(vrs[i], n, indices);
            const void *given = table_values(instance, vrs[i], n, type, values, offset, integers, function);
            if (!given) return instance_status(instance, FMU_ERROR);
            const fmu_status status = store ? variables_set(instance, indices, n, ACCESSOR[type], given, function)
                                            : variables_check(instance, indices, n, ACCESSOR[type], given, function);
            if (status != FMU_OK) return status;
            offset += n;
        }
    }
    return FMU_OK;
}

#define GET(NAME, TYPE) \
    REQUIRE_STATE_OF(FMI3_GET_VARIABLE, NAME); \
    return fmi3_status(get_values(INSTANCE, valueReferences, nValueReferences, TYPE, values, nValues, NAME))
#define SET(NAME, TYPE) \
    REQUIRE_STATE_OF(FMI3_SET_VARIABLE, NAME); \
    return fmi3_status(set_values(INSTANCE, valueReferences, nValueReferences, TYPE, values, nValues, NAME))

fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                          fmi3Float64 values[], size_t nValues)
{
    GET("fmi3GetFloat64", FLOAT64);
}

fmi3Status fmi3GetInt32(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                        fmi3Int32 values[], size_t nValues)
{
    GET("fmi3GetInt32", INT32);
}

fmi3Status fmi3GetInt64(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                        fmi3Int64 values[], size_t nValues)
{
    GET("fmi3GetInt64", INT64);
}

fmi3Status fmi3GetBoolean(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                          fmi3Boolean values[], size_t nValues)
{
    GET("fmi3GetBoolean", BOOLEAN);
}

fmi3Status fmi3SetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                          const fmi3Float64 values[], size_t nValues)
{
    SET("fmi3SetFloat64", FLOAT64);
}

fmi3Status fmi3SetInt32(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                        const fmi3Int32 values[], size_t nValues)
{
    SET("fmi3SetInt32", INT32);
}

fmi3Status fmi3SetInt64(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                        const fmi3Int64 values[], size_t nValues)
{
    SET("fmi3SetInt64", INT64);
}

fmi3Status fmi3SetBoolean(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                          const fmi3Boolean values[], size_t nValues)
{
    SET("fmi3SetBoolean", BOOLEAN);
}

/* The types no variable of these FMUs has: an empty call succeeds, any value reference is refused. */
static fmi3Status refuse_type(fmu_instance *instance, size_t n_value_references,
                              const fmi3ValueReference value_references[], const char *type, const char *function)
{
    if (n_value_references == 0) return fmi3OK;
    if (instance_null_argument(instance, value_references, function, "valueReferences")) return fmi3Error;
    instance_log(instance, FMU_ERROR, "%s: value reference %u: %s has no %s variables", function,
                 value_references[0], instance->model->info->model_identifier, type);
    return fmi3_status(instance_status(instance, FMU_ERROR));
}

#define REFUSED(DIRECTION, RULE, TYPE, VALUES_TYPE) \
    fmi3Status fmi3##DIRECTION##TYPE(fmi3Instance instance, const fmi3ValueReference valueReferences[], \
                                     size_t nValueReferences, VALUES_TYPE values[], size_t nValues) \
    { \
        (void)values, (void)nValues; \
        REQUIRE_STATE_OF(RULE, "fmi3" #DIRECTION #TYPE); \
        return refuse_type(INSTANCE, nValueReferences, valueReferences, #TYPE, "fmi3" #DIRECTION #TYPE); \
    }

REFUSED(Get, FMI3_GET_VARIABLE, Float32, fmi3Float32)
REFUSED(Get, FMI3_GET_VARIABLE, Int8, fmi3Int8)
REFUSED(Get, FMI3_GET_VARIABLE, UInt8, fmi3UInt8)
REFUSED(Get, FMI3_GET_VARIABLE, Int16, fmi3Int16)
REFUSED(Get, FMI3_GET_VARIABLE, UInt16, fmi3UInt16)
REFUSED(Get, FMI3_GET_VARIABLE, UInt32, fmi3UInt32)
REFUSED(Get, FMI3_GET_VARIABLE, UInt64, fmi3UInt64)
REFUSED(Get, FMI3_GET_VARIABLE, String, fmi3String)
REFUSED(Set, FMI3_SET_VARIABLE, Float32, const fmi3Float32)
REFUSED(Set, FMI3_SET_VARIABLE, Int8, const fmi3Int8)
REFUSED(Set, FMI3_SET_VARIABLE, UInt8, const fmi3UInt8)
REFUSED(Set, FMI3_SET_VARIABLE, Int16, const fmi3Int16)
REFUSED(Set, FMI3_SET_VARIABLE, UInt16, const fmi3UInt16)
REFUSED(Set, FMI3_SET_VARIABLE, UInt32, const fmi3UInt32)
REFUSED(Set, FMI3_SET_VARIABLE, UInt64, const fmi3UInt64)
REFUSED(Set, FMI3_SET_VARIABLE, String, const fmi3String)

fmi3Status fmi3GetBinary(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                         size_t valueSizes[], fmi3Binary values[], size_t nValues)
{
    (void)valueSizes, (void)values, (void)nValues;
    REQUIRE_STATE_OF(FMI3_GET_VARIABLE, "fmi3GetBinary");
    return refuse_type(INSTANCE, nValueReferences, valueReferences, "Binary", "fmi3GetBinary");
}

fmi3Status fmi3SetBinary(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                         const size_t valueSizes[], const fmi3Binary values[], size_t nValues)
{
    (void)valueSizes, (void)values, (void)nValues;
    REQUIRE_STATE_OF(FMI3_SET_VARIABLE, "fmi3SetBinary");
    return refuse_type(INSTANCE, nValueReferences, valueReferences, "Binary", "fmi3SetBinary");
}

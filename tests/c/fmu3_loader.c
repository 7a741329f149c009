#include "fmu3_loader.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi3FunctionTypes.h"
#include "shared_library.h"

#define FMU3_FUNCTIONS(X) \
    X(GetVersion) X(SetDebugLogging) X(InstantiateCoSimulation) X(FreeInstance) X(EnterInitializationMode) \
    X(ExitInitializationMode) X(Terminate) X(Reset) X(GetFloat64) X(SetFloat64) X(GetInt32) X(SetInt32) \
    X(GetInt64) X(SetInt64) X(GetBoolean) X(SetBoolean) X(DoStep) X(GetFMUState) X(SetFMUState) \
    X(FreeFMUState) X(SerializedFMUStateSize) X(SerializeFMUState) X(DeserializeFMUState)

/* the FMI 3.0 types of the variables, in the order of the calls of one transfer */
typedef enum { FLOAT64, INT32, INT64, BOOLEAN, N_TYPES } value_type;
static const char *const TYPE_TAGS[N_TYPES] = {"<Float64", "<Int32", "<Enumeration", "<Boolean"};
static const char FMI2_TYPES[N_TYPES] = {'R', 'I', 'E', 'B'}; /* fmu_var.type */

/* Where each scalar element of lib->vars (index = its fmu_var.vr) lives. */
typedef struct {
    fmi3ValueReference array;   /* the variable's value reference */
    unsigned first, length;     /* its first element and number of elements in lib->vars */
    value_type type;
    bool passed_on;             /* a value reference the FMU is to refuse (element_of) */
} element;

struct fmu3_binding {
    element elements[FMU_MAX_VARIABLES];
#define FMU3_POINTER(NAME) fmi3##NAME##TYPE *NAME;
    FMU3_FUNCTIONS(FMU3_POINTER)
#undef FMU3_POINTER
};

/* What fmu_lib's functions get as fmi2Component. */
typedef struct {
    const fmu_lib *lib;
    fmi3Instance instance;
    const fmi2CallbackFunctions *callbacks;
    char name[FMU_NAME_CAPACITY];
    struct {
        fmi2Boolean tolerance_defined, stop_defined;
        double tolerance, start_time, stop_time;
    } experiment; /* fmi2SetupExperiment's arguments, for fmi3EnterInitializationMode */
    double values[FMU_MAX_VARIABLES]; /* of every element: its last value set, or its start value */
} component;

/* ---- reading the description ----------------------------------------- */

static char causality_of(const char *text)
{
    return !strcmp(text, "parameter") ? 'p' : !strcmp(text, "input") ? 'i' : !strcmp(text, "output") ? 'o'
           : !strcmp(text, "local") ? 'l' : 'x';
}

/* "name", "name[i]" or "name[i,j,...]" of the k-th element (row-major) of an array of dimensions dims[n]. */
static void element_name(char *out, size_t size, const char *name, const unsigned dims[], unsigned n, unsigned k)
{
    unsigned index[8];
    for (unsigned d = n; d-- > 0;) {
        index[d] = k % dims[d] + 1;
        k /= dims[d];
    }
    int used = snprintf(out, size, "%s", name);
    for (unsigned d = 0; d < n && used > 0 && (size_t)used < size; d++) {
        used += snprintf(out + used, size - (size_t)used, "%s%u%s", d ? "," : "[", index[d], d + 1 == n ? "]" : "");
    }
}

/* The variable whose start tag is at `at` (of `type`), as its elements appended to lib->vars. */
static bool add_variable(fmu_lib *lib, const char *at, value_type type)
{
    char name[FMU_NAME_CAPACITY], text[64] = "", start[2048] = "";
    if (!fmu_xml_attribute(at, "name", name, sizeof name) ||
        !fmu_xml_attribute(at, "valueReference", text, sizeof text)) {
        return false;
    }
    const fmi3ValueReference vr = (fmi3ValueReference)strtoul(text, NULL, 10);
    const char causality = fmu_xml_attribute(at, "causality", text, sizeof text) ? causality_of(text) : 'l';
    const bool has_start = fmu_xml_attribute(at, "start", start, sizeof start);
    /* the dimensions: <Dimension start="n"/> children up to the end tag */
    unsigned dims[8], n_dims = 0, length = 1;
    const char *tag_end = strchr(at, '>');
    if (!tag_end) return false;
    if (tag_end[-1] != '/') {
        const char *end = strstr(tag_end, "</");
        for (const char *d = strstr(tag_end, "<Dimension"); d && d < end; d = strstr(d + 1, "<Dimension")) {
            /* a fixed size: the FMUs have no structural parameters */
            if (n_dims == 8 || !fmu_xml_attribute(d, "start", text, sizeof text)) return false;
            dims[n_dims] = (unsigned)strtoul(text, NULL, 10);
            length *= dims[n_dims++];
        }
    }
    if (length == 0 || lib->n_vars + length > FMU_MAX_VARIABLES) return false;
    const unsigned first = (unsigned)lib->n_vars;
    const char *value = start;
    for (unsigned k = 0; k < length; k++) {
        fmu_var *v = &lib->vars[lib->n_vars];
        element_name(v->name, sizeof v->name, name, dims, n_dims, k);
        v->vr = first + k;
        v->type = FMI2_TYPES[type];
        v->causality = causality;
        v->has_start = has_start;
        v->start = 0.0;
        if (has_start) {
            value += strspn(value, " \t\n");
            char *next = NULL;
            v->start = !strncmp(value, "true", 4) ? 1.0 : !strncmp(value, "false", 5) ? 0.0 : strtod(value, &next);
            value += next ? (size_t)(next - value) : strcspn(value, " \t\n");
        }
        lib->fmi3->elements[lib->n_vars++] = (element){.array = vr, .first = first, .length = length, .type = type};
    }
    return true;
}

static bool parse_description(fmu_lib *lib, const char *xml)
{
    const char *root = strstr(xml, "<fmiModelDescription");
    const char *cs = strstr(xml, "<CoSimulation");
    const char *variables = strstr(xml, "<ModelVariables>");
    const char *end = variables ? strstr(variables, "</ModelVariables>") : NULL;
    if (!root || !cs || !end || !fmu_xml_attribute(root, "instantiationToken", lib->guid, sizeof lib->guid) ||
        !fmu_xml_attribute(cs, "modelIdentifier", lib->identifier, sizeof lib->identifier)) {
        return false;
    }
    lib->n_vars = 0;
    for (const char *at = strchr(variables + 1, '<'); at && at < end; at = strchr(at + 1, '<')) {
        for (value_type type = FLOAT64; type < N_TYPES; type++) {
            const size_t n = strlen(TYPE_TAGS[type]);
            if (!strncmp(at, TYPE_TAGS[type], n) && (at[n] == ' ' || at[n] == '>') && !add_variable(lib, at, type)) {
                return false;
            }
        }
    }
    return lib->n_vars > 0;
}

/* ---- fmu_lib's functions ----------------------------------------------- */

static fmi2Status status2(fmi3Status status)
{
    return (fmi2Status)status; /* OK, Warning, Discard, Error, Fatal: the same numbers */
}

static const struct fmu3_binding *api(fmi2Component c)
{
    return ((const component *)c)->lib->fmi3;
}

static fmi3Instance instance_of(fmi2Component c)
{
    return ((const component *)c)->instance;
}

/* The element vr of a request for values of `type` (INT32: Int32 or Enumeration): its
 * place in lib->vars; otherwise (no such element, or one of another type) one value of
 * that type, passed on: the array's value reference or vr itself, for the FMU to refuse. */
static element element_of(const component *c, fmi2ValueReference vr, value_type type)
{
    if (vr < c->lib->n_vars) {
        const element e = c->lib->fmi3->elements[vr];
        if (e.type == type || (type == INT32 && e.type == INT64)) return e;
        return (element){.array = e.array, .length = 1, .type = type, .passed_on = true};
    }
    return (element){.array = vr, .length = 1, .type = type, .passed_on = true};
}

/* The place of element vr (of e) among the values of its array. */
static size_t index_in_array(const element *e, fmi2ValueReference vr)
{
    return e->passed_on ? 0 : vr - e->first;
}

/* One fmi3Get/Set<type> call on arrays[n] with values[] (as doubles) of all their elements. */
static fmi3Status call(const component *c, value_type type, bool set, const fmi3ValueReference arrays[], size_t n,
                       double values[], size_t n_values)
{
    const struct fmu3_binding *f = c->lib->fmi3;
    fmi3Int32 int32s[FMU_MAX_VARIABLES];
    fmi3Int64 int64s[FMU_MAX_VARIABLES];
    fmi3Boolean booleans[FMU_MAX_VARIABLES];
    for (size_t k = 0; set && k < n_values; k++) {
        int32s[k] = (fmi3Int32)values[k];
        int64s[k] = (fmi3Int64)values[k];
        booleans[k] = values[k] != 0.0;
    }
    fmi3Status status = fmi3Error;
#define ARRAY_CALL(TYPE, BUFFER) (set ? f->Set##TYPE(c->instance, arrays, n, BUFFER, n_values) \
                                      : f->Get##TYPE(c->instance, arrays, n, BUFFER, n_values))
    switch (type) {
    case FLOAT64: status = ARRAY_CALL(Float64, values); break;
    case INT32: status = ARRAY_CALL(Int32, int32s); break;
    case INT64: status = ARRAY_CALL(Int64, int64s); break;
    case BOOLEAN: status = ARRAY_CALL(Boolean, booleans); break;
    case N_TYPES: break;
    }
#undef ARRAY_CALL
    for (size_t k = 0; !set && type != FLOAT64 && k < n_values; k++) {
        values[k] = type == INT32 ? int32s[k] : type == INT64 ? (double)int64s[k] : booleans[k];
    }
    return status;
}

/* Get or set the elements vrs[n] (values[] as doubles): for each FMI 3.0 type, one call
 * on every array they belong to, whole. `fallback` is the type of a vr passed on. */
static fmi2Status transfer(component *c, const fmi2ValueReference vrs[], size_t n, double values[], bool set,
                           value_type fallback)
{
    fmi3Status worst = fmi3OK;
    for (value_type type = FLOAT64; type < N_TYPES; type++) {
        fmi3ValueReference arrays[FMU_MAX_VARIABLES];
        size_t n_arrays = 0, n_values = 0, offset_of[FMU_MAX_VARIABLES];
        double whole[FMU_MAX_VARIABLES];
        for (size_t i = 0; i < n; i++) {
            const element e = element_of(c, vrs[i], fallback);
            if (e.type != type) continue;
            size_t a = 0;
            while (a < n_arrays && arrays[a] != e.array) a++;
            if (a == n_arrays) {
                if (n_values + e.length > FMU_MAX_VARIABLES) return fmi2Fatal;
                arrays[n_arrays] = e.array;
                offset_of[n_arrays++] = n_values;
                for (unsigned k = 0; k < e.length; k++) {
                    whole[n_values + k] = e.passed_on ? 0.0 : c->values[e.first + k];
                }
                n_values += e.length;
            }
            if (set) whole[offset_of[a] + index_in_array(&e, vrs[i])] = values[i];
        }
        if (n_arrays == 0) continue;
        const fmi3Status status = call(c, type, set, arrays, n_arrays, whole, n_values);
        if (status > worst) worst = status;
        if (status > fmi3Warning) break;
        for (size_t i = 0; i < n; i++) {
            const element e = element_of(c, vrs[i], fallback);
            if (e.type != type) continue;
            size_t a = 0;
            while (arrays[a] != e.array) a++;
            const size_t k = offset_of[a] + index_in_array(&e, vrs[i]);
            if (!set) values[i] = whole[k];
            else if (!e.passed_on) c->values[vrs[i]] = whole[k];
        }
    }
    return status2(worst);
}

static fmi2Status get_real(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real value[])
{
    return transfer(c, vr, n, value, false, FLOAT64);
}

static fmi2Status set_real(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real value[])
{
    double values[FMU_MAX_VARIABLES];
    if (n > FMU_MAX_VARIABLES) return fmi2Fatal;
    memcpy(values, value, n * sizeof values[0]);
    return transfer(c, vr, n, values, true, FLOAT64);
}

/* Integers are the Int32 and the Enumeration (Int64) variables. */
static fmi2Status get_integer(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer value[])
{
    double values[FMU_MAX_VARIABLES];
    if (n > FMU_MAX_VARIABLES) return fmi2Fatal;
    const fmi2Status status = transfer(c, vr, n, values, false, INT32);
    for (size_t i = 0; i < n; i++) value[i] = (fmi2Integer)values[i];
    return status;
}

static fmi2Status set_integer(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer value[])
{
    double values[FMU_MAX_VARIABLES];
    if (n > FMU_MAX_VARIABLES) return fmi2Fatal;
    for (size_t i = 0; i < n; i++) values[i] = value[i];
    return transfer(c, vr, n, values, true, INT32);
}

static fmi2Status get_boolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean value[])
{
    double values[FMU_MAX_VARIABLES];
    if (n > FMU_MAX_VARIABLES) return fmi2Fatal;
    const fmi2Status status = transfer(c, vr, n, values, false, BOOLEAN);
    for (size_t i = 0; i < n; i++) value[i] = values[i] != 0.0;
    return status;
}

static fmi2Status set_boolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean value[])
{
    double values[FMU_MAX_VARIABLES];
    if (n > FMU_MAX_VARIABLES) return fmi2Fatal;
    for (size_t i = 0; i < n; i++) values[i] = value[i] != 0;
    return transfer(c, vr, n, values, true, BOOLEAN);
}

static void start_values(component *c)
{
    for (size_t i = 0; i < c->lib->n_vars; i++) c->values[i] = c->lib->vars[i].start;
}

static fmi2Status set_debug_logging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String categories[])
{
    return status2(api(c)->SetDebugLogging(instance_of(c), on != fmi2False, n, categories));
}

static void free_instance(fmi2Component c)
{
    if (!c) return;
    api(c)->FreeInstance(instance_of(c));
    free(c);
}

static fmi2Status setup_experiment(fmi2Component c, fmi2Boolean tolerance_defined, fmi2Real tolerance,
                                   fmi2Real start_time, fmi2Boolean stop_defined, fmi2Real stop_time)
{
    component *k = c;
    k->experiment.tolerance_defined = tolerance_defined;
    k->experiment.stop_defined = stop_defined;
    k->experiment.tolerance = tolerance;
    k->experiment.start_time = start_time;
    k->experiment.stop_time = stop_time;
    return fmi2OK;
}

static fmi2Status enter_initialization_mode(fmi2Component c)
{
    const component *k = c;
    return status2(api(c)->EnterInitializationMode(k->instance, k->experiment.tolerance_defined != fmi2False,
                                                   k->experiment.tolerance, k->experiment.start_time,
                                                   k->experiment.stop_defined != fmi2False,
                                                   k->experiment.stop_time));
}

static fmi2Status exit_initialization_mode(fmi2Component c)
{
    return status2(api(c)->ExitInitializationMode(instance_of(c)));
}

static fmi2Status terminate(fmi2Component c)
{
    return status2(api(c)->Terminate(instance_of(c)));
}

static fmi2Status reset(fmi2Component c)
{
    const fmi3Status status = api(c)->Reset(instance_of(c));
    if (status <= fmi3Warning) start_values(c);
    return status2(status);
}

static fmi2Status do_step(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean no_set_prior)
{
    fmi3Boolean event = fmi3False, terminate_simulation = fmi3False, early = fmi3False;
    fmi3Float64 last = t;
    return status2(api(c)->DoStep(instance_of(c), t, h, no_set_prior != fmi2False, &event, &terminate_simulation,
                                  &early, &last));
}

static fmi2Status get_state(fmi2Component c, fmi2FMUstate *state)
{
    return status2(api(c)->GetFMUState(instance_of(c), state));
}

static fmi2Status set_state(fmi2Component c, fmi2FMUstate state)
{
    return status2(api(c)->SetFMUState(instance_of(c), state));
}

static fmi2Status free_state(fmi2Component c, fmi2FMUstate *state)
{
    return status2(api(c)->FreeFMUState(instance_of(c), state));
}

static fmi2Status serialized_size(fmi2Component c, fmi2FMUstate state, size_t *size)
{
    return status2(api(c)->SerializedFMUStateSize(instance_of(c), state, size));
}

static fmi2Status serialize(fmi2Component c, fmi2FMUstate state, fmi2Byte bytes[], size_t size)
{
    return status2(api(c)->SerializeFMUState(instance_of(c), state, (fmi3Byte *)bytes, size));
}

static fmi2Status deserialize(fmi2Component c, const fmi2Byte bytes[], size_t size, fmi2FMUstate *state)
{
    return status2(api(c)->DeserializeFMUState(instance_of(c), (const fmi3Byte *)bytes, size, state));
}

/* fmi3's logger, the messages handed to the fmi2 logger of the component's callbacks */
static void log_message(fmi3InstanceEnvironment environment, fmi3Status status, fmi3String category,
                        fmi3String message)
{
    const component *c = environment;
    if (c->callbacks->logger) {
        c->callbacks->logger(c->callbacks->componentEnvironment, c->name, status2(status), category, "%s", message);
    }
}

fmi2Component fmu3_instantiate(const fmu_lib *lib, const char *name, const char *token, const char *resource_path,
                               const fmi2CallbackFunctions *callbacks, bool logging_on)
{
    component *c = calloc(1, sizeof *c);
    if (!c) return NULL;
    c->lib = lib;
    c->callbacks = callbacks;
    snprintf(c->name, sizeof c->name, "%s", name ? name : "");
    start_values(c);
    c->instance = lib->fmi3->InstantiateCoSimulation(name, token, resource_path, fmi3False, logging_on, fmi3False,
                                                     fmi3False, NULL, 0, c, log_message, NULL);
    if (!c->instance) {
        free(c);
        return NULL;
    }
    return c;
}

/* ---- loading ------------------------------------------------------------ */

bool fmu3_load(fmu_lib *lib, const char *folder, const char *xml)
{
    lib->fmi3 = calloc(1, sizeof *lib->fmi3);
    if (!lib->fmi3 || !parse_description(lib, xml)) {
        fprintf(stderr, "fmu_load: cannot parse the FMI 3.0 modelDescription.xml of %s\n", folder);
        fmu3_unload(lib);
        return false;
    }
    char absolute[PATH_MAX_URI - sizeof "/resources/"], path[PATH_MAX_URI];
    if (!absolute_path(folder, absolute, sizeof absolute)) snprintf(absolute, sizeof absolute, "%s", folder);
    snprintf(lib->resource_uri, sizeof lib->resource_uri, "%s%cresources%c", absolute, PATH_SEPARATOR,
             PATH_SEPARATOR);
    snprintf(path, sizeof path, "%s/binaries/" FMU3_PLATFORM "/%s" FMU_LIBRARY_SUFFIX, folder, lib->identifier);
    char error[1024];
    lib->handle = library_open(path, error, sizeof error);
    if (!lib->handle) {
        fprintf(stderr, "fmu_load: %s\n", error);
        fmu3_unload(lib);
        return false;
    }
#define FMU3_RESOLVE(NAME)                                                           \
    *(void **)&lib->fmi3->NAME = library_symbol(lib->handle, "fmi3" #NAME);          \
    if (!lib->fmi3->NAME) {                                                          \
        fprintf(stderr, "fmu_load: %s has no fmi3" #NAME "\n", path);                \
        fmu_unload(lib);                                                             \
        return false;                                                                \
    }
    FMU3_FUNCTIONS(FMU3_RESOLVE)
#undef FMU3_RESOLVE
    lib->GetVersion = lib->fmi3->GetVersion;
    lib->SetDebugLogging = set_debug_logging;
    lib->FreeInstance = free_instance;
    lib->SetupExperiment = setup_experiment;
    lib->EnterInitializationMode = enter_initialization_mode;
    lib->ExitInitializationMode = exit_initialization_mode;
    lib->Terminate = terminate;
    lib->Reset = reset;
    lib->GetReal = get_real;
    lib->SetReal = set_real;
    lib->GetInteger = get_integer;
    lib->SetInteger = set_integer;
    lib->GetBoolean = get_boolean;
    lib->SetBoolean = set_boolean;
    lib->GetFMUstate = get_state;
    lib->SetFMUstate = set_state;
    lib->FreeFMUstate = free_state;
    lib->SerializedFMUstateSize = serialized_size;
    lib->SerializeFMUstate = serialize;
    lib->DeSerializeFMUstate = deserialize;
    lib->DoStep = do_step;
    return true;
}

void fmu3_unload(fmu_lib *lib)
{
    free(lib->fmi3);
    lib->fmi3 = NULL;
}

/* One co-simulation driver for every platform and both editions the FMUs carry:
 * it loads the unpacked FMUs' binaries as importers do (fmu_loader.c,
 * shared_library.c: dlopen on Linux, LoadLibrary on Windows, so the same source
 * built with MinGW-w64 runs the Windows DLLs under Wine, and built for aarch64
 * runs under qemu-user) and writes what it computed, so that the results of two
 * platforms can be compared number for number. FMI 3.0 FMUs are driven through
 * the same calls, which fmu3_loader.c maps to the fmi3 functions on whole arrays.
 *
 *   fmu_driver ROOT OUT_DIR [SCENARIO.params ...] [--checks]
 *
 * ROOT holds the unpacked FMUs (of one edition) SpacecraftPlant/, AttitudeController/ and
 * AttitudeLoop/. For each parameter file NAME.params it writes, in OUT_DIR:
 *   NAME-closed-loop.csv  plant and controller coupled (Gauss-Seidel, as the
 *                         project's master: plant outputs -> controller inputs,
 *                         controller M_c -> plant, doStep plant, doStep controller)
 *   NAME-loop-fmu.csv     AttitudeLoop with the same parameters ("plant.x", "controller.x")
 *   NAME-open-loop.csv    each FMU alone: the plant driven by a prescribed torque,
 *                         the controller fed the plant's outputs, its torque not applied
 * A parameter file has lines "stop BITS", "step BITS" (s), "record N" (every
 * N-th communication point is written) and "plant|controller NAME BITS", BITS
 * the IEEE 754 bits of the value in hex (exact whatever the C runtime's
 * strtod). Every CSV value is printed %.17g.
 *
 * --checks runs bad calls and bad inputs of docs/ROBUSTNESS.md (each must be
 * refused with its status and a logged message, without a crash), the FMU-state
 * round trip and 100 instantiate/free cycles, and writes OUT_DIR/checks.log
 * (one line per case: name, status, logged message). The exit status is 1 when
 * anything was not as expected. */
#define __USE_MINGW_ANSI_STDIO 1 /* C99 printf and %.17g on Windows too */

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmu_loader.h"
#include "harness_common.h"
#include "scenario.h"
#include "shared_library.h"

#define FMU_COUNT_OF(ARRAY) (sizeof(ARRAY) / sizeof((ARRAY)[0]))

unsigned harness_failures = 0;

enum { MAX_PARAMETERS = 128, MAX_CONNECTIONS = 32, PATH_CAPACITY = 4096 };

typedef struct {
    char component[32]; /* "plant" or "controller" */
    char name[FMU_NAME_CAPACITY];
    double value;
} parameter;

typedef struct {
    double stop_time, step; /* s */
    long record_interval;
    parameter parameters[MAX_PARAMETERS];
    size_t n_parameters;
} scenario_file;

typedef struct {
    fmu_lib plant, controller, loop;
} fmu_set;

static double from_bits(const char *hex)
{
    const uint64_t bits = strtoull(hex, NULL, 16);
    double value;
    memcpy(&value, &bits, sizeof value);
    return value;
}

static bool read_scenario_file(const char *path, scenario_file *s)
{
    FILE *file = fopen(path, "r");
    if (!file) {
        fprintf(stderr, "cannot read %s\n", path);
        return false;
    }
    memset(s, 0, sizeof *s);
    char line[512], key[32], name[FMU_NAME_CAPACITY], bits[32];
    bool ok = true;
    while (ok && fgets(line, sizeof line, file)) {
        if (sscanf(line, "stop %31s", bits) == 1) {
            s->stop_time = from_bits(bits);
        } else if (sscanf(line, "step %31s", bits) == 1) {
            s->step = from_bits(bits);
        } else if (sscanf(line, "record %ld", &s->record_interval) == 1) {
            continue;
        } else if (sscanf(line, "%31s %95s %31s", key, name, bits) == 3 && s->n_parameters < MAX_PARAMETERS &&
                   (!strcmp(key, "plant") || !strcmp(key, "controller"))) {
            parameter *p = &s->parameters[s->n_parameters++];
            snprintf(p->component, sizeof p->component, "%s", key);
            snprintf(p->name, sizeof p->name, "%s", name);
            p->value = from_bits(bits);
        } else if (line[0] != '\n' && line[0] != '#') {
            fprintf(stderr, "%s: cannot read the line %s", path, line);
            ok = false;
        }
    }
    fclose(file);
    return ok && s->step > 0.0 && s->stop_time > 0.0 && s->record_interval > 0;
}

/* The scenario's parameters of `component` into `lib`; `prefix` is prepended to each name. */
static fmi2Status set_parameters(const fmu_lib *lib, fmi2Component c, const scenario_file *s,
                                 const char *component, const char *prefix)
{
    fmi2Status worst = fmi2OK;
    char name[2 * FMU_NAME_CAPACITY];
    for (size_t i = 0; i < s->n_parameters; i++) {
        const parameter *p = &s->parameters[i];
        if (component && strcmp(p->component, component)) continue;
        snprintf(name, sizeof name, "%s%s", prefix ? prefix : "", p->name);
        const fmi2Status status = set_by_name(lib, c, name, p->value);
        if (status > worst) worst = status;
    }
    return worst;
}

/* ---- recording ------------------------------------------------------- */

typedef struct {
    const fmu_lib *lib;
    fmi2Component c;
    const char *prefix;
    fmi2ValueReference vr[FMU_MAX_VARIABLES];
    const char *names[FMU_MAX_VARIABLES];
    size_t n;
} recorder;

/* Every Real output of lib, in table order. */
static void recorder_init(recorder *r, const fmu_lib *lib, fmi2Component c, const char *prefix)
{
    r->lib = lib;
    r->c = c;
    r->prefix = prefix;
    r->n = 0;
    for (size_t i = 0; i < lib->n_vars; i++) {
        if (lib->vars[i].type == 'R' && lib->vars[i].causality == 'o') {
            r->vr[r->n] = lib->vars[i].vr;
            r->names[r->n++] = lib->vars[i].name;
        }
    }
}

static void write_header(FILE *out, const recorder *recorders, size_t n)
{
    fputs("time", out);
    for (size_t k = 0; k < n; k++) {
        for (size_t i = 0; i < recorders[k].n; i++) fprintf(out, ",%s%s", recorders[k].prefix, recorders[k].names[i]);
    }
    fputc('\n', out);
}

static fmi2Status write_row(FILE *out, double time, const recorder *recorders, size_t n)
{
    fmi2Status worst = fmi2OK;
    fprintf(out, "%.17g", time);
    for (size_t k = 0; k < n; k++) {
        fmi2Real values[FMU_MAX_VARIABLES];
        const fmi2Status status = recorders[k].lib->GetReal(recorders[k].c, recorders[k].vr, recorders[k].n, values);
        if (status > worst) worst = status;
        for (size_t i = 0; i < recorders[k].n; i++) fprintf(out, ",%.17g", values[i]);
    }
    fputc('\n', out);
    return worst;
}

static FILE *open_output(const char *out_dir, const char *scenario, const char *kind)
{
    char path[PATH_CAPACITY];
    snprintf(path, sizeof path, "%s/%s-%s.csv", out_dir, scenario, kind);
    FILE *file = fopen(path, "w");
    if (!file) fprintf(stderr, "cannot write %s\n", path);
    return file;
}

/* ---- connections: the controller's inputs from the plant's outputs of the same name */

typedef struct {
    fmi2ValueReference from[MAX_CONNECTIONS], to[MAX_CONNECTIONS];
    size_t n;
} connections;

static void connect_by_name(connections *links, const fmu_lib *from, const fmu_lib *to)
{
    links->n = 0;
    for (size_t i = 0; i < to->n_vars && links->n < MAX_CONNECTIONS; i++) {
        if (to->vars[i].causality != 'i') continue;
        const fmu_var *source = fmu_find(from, to->vars[i].name);
        if (source && source->causality == 'o') {
            links->from[links->n] = source->vr;
            links->to[links->n++] = to->vars[i].vr;
        }
    }
}

static fmi2Status transfer(const connections *links, const fmu_lib *from, fmi2Component from_c, const fmu_lib *to,
                           fmi2Component to_c)
{
    fmi2Real values[MAX_CONNECTIONS];
    fmi2Status status = from->GetReal(from_c, links->from, links->n, values);
    if (status > fmi2Warning) return status;
    const fmi2Status set = to->SetReal(to_c, links->to, links->n, values);
    return set > status ? set : status;
}

static fmi2Component start(const fmu_lib *lib, const char *name, const fmi2CallbackFunctions *callbacks,
                           const scenario_file *s, const char *component, const char *prefix)
{
    fmi2Component c = fmu_instantiate(lib, name, callbacks, false);
    if (!c) return NULL;
    EXPECT_AT_MOST(lib->SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2True, s->stop_time), fmi2OK, name);
    EXPECT_AT_MOST(set_parameters(lib, c, s, component, prefix), fmi2OK, name);
    EXPECT_AT_MOST(lib->EnterInitializationMode(c), fmi2OK, name);
    return c;
}

/* ---- the runs of one scenario ---------------------------------------- */

/* False when the run ends at this step: a step discarded (a singular attitude) ends it
 * as it ends the project's master's, with the results up to the last point reached. */
static bool stepped(fmi2Status status, const char *what, double t)
{
    if (status == fmi2Discard) {
        printf("%s discarded the step from t = %.17g: the run ends there\n", what, t);
        return false;
    }
    EXPECT_AT_MOST(status, fmi2OK, what);
    return true;
}

static long step_count(const scenario_file *s)
{
    return lround(s->stop_time / s->step);
}

/* The prescribed torque of the open-loop run, N.m: small, smooth, about every axis. */
static void prescribed_torque(double t, double m[3])
{
    m[0] = 2e-3 * sin(0.05 * t);
    m[1] = -1e-3 * cos(0.03 * t);
    m[2] = 1.5e-3 * sin(0.02 * t + 0.5);
}

/* Plant and controller, the controller fed the plant's outputs at each communication
 * point. closed: the controller's M_c drives the plant (the project's Gauss-Seidel
 * loop); otherwise each FMU runs alone: the plant gets the prescribed torque, the
 * controller's is recorded only, for at most 2000 steps (the attitude drifts, and a
 * law with a singularity would meet it). */
static void run_plant_and_controller(const fmu_set *fmus, const scenario_file *s, const char *out_dir,
                                     const char *scenario, bool closed)
{
    log_sink sink = {.echo = true};
    const fmi2CallbackFunctions callbacks = log_sink_callbacks(&sink);
    const fmu_lib *plant = &fmus->plant, *controller = &fmus->controller;
    fmi2Component p = start(plant, "plant", &callbacks, s, "plant", NULL);
    fmi2Component c = start(controller, "controller", &callbacks, s, "controller", NULL);
    FILE *out = open_output(out_dir, scenario, closed ? "closed-loop" : "open-loop");
    if (!p || !c || !out) {
        EXPECT_TRUE(false, "instantiate plant and controller and open the CSV");
        return;
    }
    const fmi2ValueReference m_c[3] = {fmu_vr(plant, "M_c[1]"), fmu_vr(plant, "M_c[2]"), fmu_vr(plant, "M_c[3]")};
    connections measured, torque;
    connect_by_name(&measured, plant, controller);
    connect_by_name(&torque, controller, plant);
    recorder recorders[2];
    recorder_init(&recorders[0], plant, p, "plant.");
    recorder_init(&recorders[1], controller, c, "controller.");
    const long n = closed || step_count(s) < 2000 ? step_count(s) : 2000;
    /* k = 0 is the exchange of initialization mode, then one per communication point */
    for (long k = 0; k <= n && harness_failures == 0; k++) {
        const double t = (double)k * s->step;
        if (!closed) {
            double prescribed[3];
            prescribed_torque(t, prescribed);
            EXPECT_AT_MOST(plant->SetReal(p, m_c, 3, prescribed), fmi2OK, "prescribed torque");
        }
        EXPECT_AT_MOST(transfer(&measured, plant, p, controller, c), fmi2Warning, "plant -> controller");
        if (closed) EXPECT_AT_MOST(transfer(&torque, controller, c, plant, p), fmi2Warning, "controller -> plant");
        if (k == 0) {
            EXPECT_AT_MOST(plant->ExitInitializationMode(p), fmi2OK, "plant exit");
            EXPECT_AT_MOST(controller->ExitInitializationMode(c), fmi2OK, "controller exit");
            write_header(out, recorders, 2);
        }
        if (k % s->record_interval == 0 || k == n) {
            EXPECT_AT_MOST(write_row(out, t, recorders, 2), fmi2Warning, "record");
        }
        if (k == n) break;
        if (!stepped(plant->DoStep(p, t, s->step, fmi2True), "plant doStep", t) ||
            !stepped(controller->DoStep(c, t, s->step, fmi2True), "controller doStep", t)) {
            break;
        }
    }
    fclose(out);
    plant->Terminate(p);
    controller->Terminate(c);
    plant->FreeInstance(p);
    controller->FreeInstance(c);
}

static void run_loop_fmu(const fmu_set *fmus, const scenario_file *s, const char *out_dir, const char *scenario)
{
    log_sink sink = {.echo = true};
    const fmi2CallbackFunctions callbacks = log_sink_callbacks(&sink);
    const fmu_lib *loop = &fmus->loop;
    fmi2Component l = fmu_instantiate(loop, "loop", &callbacks, false);
    FILE *out = open_output(out_dir, scenario, "loop-fmu");
    if (!l || !out) {
        EXPECT_TRUE(false, "loop FMU: instantiate and open the CSV");
        return;
    }
    EXPECT_AT_MOST(loop->SetupExperiment(l, fmi2False, 0.0, 0.0, fmi2True, s->stop_time), fmi2OK, "loop setup");
    EXPECT_AT_MOST(set_parameters(loop, l, s, "plant", "plant."), fmi2OK, "loop plant parameters");
    EXPECT_AT_MOST(set_parameters(loop, l, s, "controller", "controller."), fmi2OK, "loop controller parameters");
    EXPECT_AT_MOST(set_by_name(loop, l, "loopStep", s->step), fmi2OK, "loopStep");
    EXPECT_AT_MOST(loop->EnterInitializationMode(l), fmi2OK, "loop enter");
    EXPECT_AT_MOST(loop->ExitInitializationMode(l), fmi2OK, "loop exit");
    recorder outputs;
    recorder_init(&outputs, loop, l, "");
    write_header(out, &outputs, 1);
    const long n = step_count(s);
    long k = 0;
    for (; k < n && harness_failures == 0; k++) {
        const double t = (double)k * s->step;
        if (k % s->record_interval == 0) EXPECT_AT_MOST(write_row(out, t, &outputs, 1), fmi2Warning, "record");
        if (!stepped(loop->DoStep(l, t, s->step, fmi2True), "loop doStep", t)) break;
    }
    if (k == n) EXPECT_AT_MOST(write_row(out, (double)n * s->step, &outputs, 1), fmi2Warning, "record");
    fclose(out);
    loop->Terminate(l);
    loop->FreeInstance(l);
}

static bool run_scenario(const fmu_set *fmus, const char *path, const char *out_dir)
{
    scenario_file s;
    if (!read_scenario_file(path, &s)) return false;
    char scenario[256];
    const char *base = strrchr(path, '/');
    snprintf(scenario, sizeof scenario, "%s", base ? base + 1 : path);
    char *dot = strrchr(scenario, '.');
    if (dot) *dot = '\0';
    run_plant_and_controller(fmus, &s, out_dir, scenario, true);
    run_loop_fmu(fmus, &s, out_dir, scenario);
    run_plant_and_controller(fmus, &s, out_dir, scenario, false);
    return harness_failures == 0;
}

/* ---- --checks: bad calls and bad inputs, FMU state, instantiate/free ---- */

/* What the checks expect of each edition */
typedef struct {
    const char *prefix;         /* of the FMI functions and status names: "fmi2" or "fmi3" */
    const char *token_mismatch; /* the refusal of a wrong GUID (3.0: instantiation token) */
    const char *locations[4];   /* fmuResourceLocation (3.0: resourcePath) forms other importers pass */
} edition;

static const edition FMI2 = {"fmi2", "fmuGUID does not match",
                             {"file:///C:/Program%20Files/FMUs/resources", "file:/C:/FMUs/resources",
                              "file://localhost/C:/FMUs/resources", NULL}};
static const edition FMI3 = {"fmi3", "instantiationToken does not match",
                             {"C:\\Program Files\\FMUs\\resources\\", "/opt/fmus/resources/", NULL, NULL}};

typedef struct {
    const edition *edition;
    FILE *log;
    char messages[8192]; /* every message logged since the last case, "; " between them */
    fmi2CallbackFunctions callbacks;
} checks;

static void record_message(fmi2ComponentEnvironment environment, fmi2String instance_name, fmi2Status status,
                           fmi2String category, fmi2String message, ...)
{
    (void)instance_name, (void)status, (void)category;
    checks *k = environment;
    char text[2048];
    va_list args;
    va_start(args, message);
    vsnprintf(text, sizeof text, message, args);
    va_end(args);
    const size_t used = strlen(k->messages);
    snprintf(k->messages + used, sizeof k->messages - used, "%s%s", used ? "; " : "", text);
}

/* One refusal: `status` must be `expected` and the logged messages must contain `fragment`. */
static void expect_refusal(checks *k, const char *name, fmi2Status status, fmi2Status expected, const char *fragment)
{
    /* the status named as the edition names it: fmu_status_name's without "fmi2" */
    fprintf(k->log, "%s | %s%s | %s\n", name, k->edition->prefix, fmu_status_name(status) + strlen("fmi2"),
            k->messages);
    EXPECT_STATUS(status, expected, name);
    if (!k->messages[0] || !strstr(k->messages, fragment)) {
        harness_failures++;
        fprintf(stderr, "%s: the logged messages \"%s\" do not contain \"%s\"\n", name, k->messages, fragment);
    }
    k->messages[0] = '\0';
}

static fmi2Component fresh(checks *k, const fmu_lib *lib)
{
    fmi2Component c = fmu_instantiate(lib, "checked", &k->callbacks, false);
    EXPECT_TRUE(c != NULL, "fmi2Instantiate");
    k->messages[0] = '\0';
    return c;
}

static void expect_no_instance(checks *k, const char *name, fmi2Component c, const char *fragment)
{
    expect_refusal(k, name, c ? fmi2OK : fmi2Error, fmi2Error, fragment);
}

static fmi2Component initialized(checks *k, const fmu_lib *lib, double stop_time)
{
    fmi2Component c = fresh(k, lib);
    if (!c) return NULL;
    lib->SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2True, stop_time);
    lib->EnterInitializationMode(c);
    EXPECT_AT_MOST(lib->ExitInitializationMode(c), fmi2OK, "initialization with the start values");
    k->messages[0] = '\0';
    return c;
}

static void check_instantiation(checks *k, const fmu_lib *plant)
{
    expect_no_instance(k, "instantiate with a wrong GUID",
                       fmu_instantiate_as(plant, "plant", "{00000000-0000-0000-0000-000000000000}",
                                          plant->resource_uri, &k->callbacks, false),
                       k->edition->token_mismatch);
    expect_no_instance(k, "instantiate with an empty name",
                       fmu_instantiate_as(plant, "", plant->guid, plant->resource_uri, &k->callbacks, false),
                       "instanceName is empty");
    /* the resource locations importers pass on Windows and elsewhere, and none: none is refused */
    const char *const *locations = k->edition->locations;
    for (size_t i = 0; i == 0 || locations[i - 1]; i++) {
        fmi2Component c = fmu_instantiate_as(plant, "plant", plant->guid, i ? locations[i - 1] : plant->resource_uri,
                                             &k->callbacks, false);
        EXPECT_TRUE(c != NULL, "instantiate with each form of the resource location");
        plant->FreeInstance(c);
    }
}

static void check_bad_calls(checks *k, const fmu_lib *plant, const fmu_lib *controller)
{
    fmi2Component p = fresh(k, plant);
    char illegal[64];
    snprintf(illegal, sizeof illegal, "%sDoStep: illegal call in state instantiated", k->edition->prefix);
    expect_refusal(k, "doStep before initialization", plant->DoStep(p, 0.0, 0.01, fmi2True), fmi2Error, illegal);
    plant->FreeInstance(p);
    const fmi2ValueReference parameterization = fmu_vr(plant, "parameterization");
    const fmi2Integer zero = 0, five = 5;
    p = fresh(k, plant);
    expect_refusal(k, "parameterization = 0", plant->SetInteger(p, &parameterization, 1, &zero), fmi2Error,
                   "parameterization = 0 is not a value of");
    plant->FreeInstance(p);
    p = fresh(k, plant);
    expect_refusal(k, "parameterization = 5", plant->SetInteger(p, &parameterization, 1, &five), fmi2Error,
                   "(1..4)");
    plant->FreeInstance(p);
    const fmi2ValueReference j11 = fmu_vr(plant, "J[1,1]");
    const fmi2Real nan_value = NAN;
    p = fresh(k, plant);
    expect_refusal(k, "J[1,1] = NaN", plant->SetReal(p, &j11, 1, &nan_value), fmi2Error, "J[1,1] = nan");
    plant->FreeInstance(p);
    const fmi2ValueReference phi1 = fmu_vr(plant, "Phi_start[1]");
    const fmi2Real beyond = 1.56;
    p = fresh(k, plant);
    plant->SetReal(p, &phi1, 1, &beyond);
    plant->SetupExperiment(p, fmi2False, 0.0, 0.0, fmi2True, 1.0);
    plant->EnterInitializationMode(p);
    expect_refusal(k, "Phi_start[1] = 1.56 rad, beyond gammaMax", plant->ExitInitializationMode(p), fmi2Error,
                   "1.56");
    plant->FreeInstance(p);

    fmi2Component c = fresh(k, controller);
    const fmi2ValueReference tau = fmu_vr(controller, "tau");
    const fmi2Real negative = -0.5;
    controller->SetReal(c, &tau, 1, &negative);
    controller->SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2True, 1.0);
    controller->EnterInitializationMode(c);
    expect_refusal(k, "tau = -0.5", controller->ExitInitializationMode(c), fmi2Error, "tau = -0.5 must be > 0");
    EXPECT_STATUS(controller->Reset(c), fmi2OK, "reset after tau = -0.5");
    controller->SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2True, 1.0);
    controller->EnterInitializationMode(c);
    EXPECT_STATUS(controller->ExitInitializationMode(c), fmi2OK, "a valid run after fmi2Reset");
    const fmi2ValueReference lambda1 = fmu_vr(controller, "Lambda[1]");
    const fmi2Real inf_value = INFINITY;
    expect_refusal(k, "input Lambda[1] = +Inf", controller->SetReal(c, &lambda1, 1, &inf_value), fmi2Error,
                   "Lambda[1] = inf");
    controller->FreeInstance(c);

    p = initialized(k, plant, 1.0);
    expect_refusal(k, "doStep at a wrong communication point", plant->DoStep(p, 0.5, 0.01, fmi2True),
                   fmi2Error, "does not match the FMU time");
    plant->FreeInstance(p);
    const fmi2Real tiny = -1e-5;
    p = initialized(k, plant, 1.0);
    expect_refusal(k, "doStep with a step of -1e-5 s", plant->DoStep(p, 0.0, tiny, fmi2True), fmi2Error,
                   "communicationStepSize = -1e-05 must be > 0");
    plant->FreeInstance(p);
    p = initialized(k, plant, 1.0);
    expect_refusal(k, "doStep past stopTime", plant->DoStep(p, 0.0, 2.0, fmi2True), fmi2Error,
                   "goes past stopTime = 1");
    plant->FreeInstance(p);
    p = initialized(k, plant, 1.0);
    const fmi2ValueReference unknown = 100000;
    fmi2Real value;
    expect_refusal(k, "getting a Real of an unknown value reference", plant->GetReal(p, &unknown, 1, &value), fmi2Error,
                   "value reference 100000");
    plant->FreeInstance(p);
    p = initialized(k, plant, 1.0);
    const fmi2String categories[] = {"noSuchCategory"};
    expect_refusal(k, "setDebugLogging with an unknown category", plant->SetDebugLogging(p, fmi2True, 1, categories),
                   fmi2Warning, "unknown log category 'noSuchCategory'");
    plant->FreeInstance(p);
}

/* Serialized state of `lib`'s instance c into a malloc'ed buffer of *size bytes. */
static fmi2Byte *serialized(const fmu_lib *lib, fmi2Component c, size_t *size)
{
    fmi2FMUstate state = NULL;
    EXPECT_STATUS(lib->GetFMUstate(c, &state), fmi2OK, "fmi2GetFMUstate");
    EXPECT_STATUS(lib->SerializedFMUstateSize(c, state, size), fmi2OK, "fmi2SerializedFMUstateSize");
    fmi2Byte *blob = malloc(*size);
    EXPECT_STATUS(lib->SerializeFMUstate(c, state, blob, *size), fmi2OK, "fmi2SerializeFMUstate");
    EXPECT_STATUS(lib->FreeFMUstate(c, &state), fmi2OK, "fmi2FreeFMUstate");
    return blob;
}

static void check_bad_states(checks *k, const fmu_lib *plant, const fmu_lib *controller)
{
    fmi2Component p = initialized(k, plant, 10.0), c = initialized(k, controller, 10.0);
    size_t size = 0, controller_size = 0;
    fmi2Byte *blob = serialized(plant, p, &size);
    fmi2Byte *controller_blob = serialized(controller, c, &controller_size);
    fmi2FMUstate state = NULL;
    expect_refusal(k, "deserializing a truncated blob",
                   plant->DeSerializeFMUstate(p, blob, size / 2, &state), fmi2Error, "");
    EXPECT_TRUE(state == NULL, "no state from a truncated blob");
    blob[size - 1] ^= 0x40;
    expect_refusal(k, "deserializing a blob with a flipped byte",
                   plant->DeSerializeFMUstate(p, blob, size, &state), fmi2Error, "checksum mismatch");
    expect_refusal(k, "deserializing the controller's blob",
                   plant->DeSerializeFMUstate(p, controller_blob, controller_size, &state), fmi2Error, "");
    free(blob);
    free(controller_blob);
    plant->FreeInstance(p);
    controller->FreeInstance(c);
}

/* AttitudeLoop from its start values: state taken at step 100 of 200, then the
 * continuation from the live state, from a deserialized copy, and in a fresh
 * instance must be bit-identical to the uninterrupted run. */
static void check_state_round_trip(checks *k, const fmu_lib *loop)
{
    enum { STEPS = 200, SAVED_AT = 100 };
    const double h = 0.05;
    recorder r;
    fmi2Component a = initialized(k, loop, STEPS * h);
    recorder_init(&r, loop, a, "");
    static fmi2Real reference[STEPS - SAVED_AT][FMU_MAX_VARIABLES], replay[FMU_MAX_VARIABLES];
    fmi2FMUstate live = NULL;
    for (int i = 0; i < STEPS; i++) {
        if (i == SAVED_AT) EXPECT_STATUS(loop->GetFMUstate(a, &live), fmi2OK, "fmi2GetFMUstate");
        EXPECT_STATUS(loop->DoStep(a, i * h, h, fmi2False), fmi2OK, "doStep");
        if (i >= SAVED_AT) loop->GetReal(a, r.vr, r.n, reference[i - SAVED_AT]);
    }
    size_t size = 0;
    EXPECT_STATUS(loop->SerializedFMUstateSize(a, live, &size), fmi2OK, "fmi2SerializedFMUstateSize");
    fmi2Byte *blob = malloc(size);
    EXPECT_STATUS(loop->SerializeFMUstate(a, live, blob, size), fmi2OK, "fmi2SerializeFMUstate");
    fmi2Component other = fmu_instantiate(loop, "other", &k->callbacks, false);
    fmi2FMUstate copy = NULL;
    EXPECT_STATUS(loop->DeSerializeFMUstate(other, blob, size, &copy), fmi2OK, "fmi2DeSerializeFMUstate");
    const struct {
        fmi2Component c;
        fmi2FMUstate state;
        const char *name;
    } restores[] = {{a, live, "from fmi2GetFMUstate"}, {other, copy, "deserialized in a fresh instance"}};
    unsigned identical = 0;
    for (size_t m = 0; m < FMU_COUNT_OF(restores); m++) {
        EXPECT_STATUS(loop->SetFMUstate(restores[m].c, restores[m].state), fmi2OK, "fmi2SetFMUstate");
        bool same = true;
        for (int i = SAVED_AT; i < STEPS; i++) {
            EXPECT_STATUS(loop->DoStep(restores[m].c, i * h, h, fmi2False), fmi2OK, "doStep after fmi2SetFMUstate");
            loop->GetReal(restores[m].c, r.vr, r.n, replay);
            same = same && !memcmp(replay, reference[i - SAVED_AT], r.n * sizeof replay[0]);
        }
        EXPECT_TRUE(same, restores[m].name);
        identical += same;
    }
    fprintf(k->log, "FMU state round trip (%zu-byte blob) | %u of 2 continuations bit-identical |\n", size,
            identical);
    loop->FreeFMUstate(a, &live);
    loop->FreeFMUstate(other, &copy);
    free(blob);
    loop->FreeInstance(other);
    loop->FreeInstance(a);
}

static void check_instantiate_free_cycles(checks *k, const fmu_set *fmus)
{
    enum { CYCLES = 100, STEPS = 5 };
    const fmu_lib *libs[] = {&fmus->plant, &fmus->controller, &fmus->loop};
    for (size_t m = 0; m < FMU_COUNT_OF(libs); m++) {
        const fmu_lib *lib = libs[m];
        recorder r;
        fmi2Real first[FMU_MAX_VARIABLES], values[FMU_MAX_VARIABLES];
        unsigned same = 0;
        for (int cycle = 0; cycle < CYCLES; cycle++) {
            fmi2Component c = initialized(k, lib, 1.0);
            if (!c) break;
            recorder_init(&r, lib, c, "");
            for (int i = 0; i < STEPS; i++) EXPECT_STATUS(lib->DoStep(c, i * 0.01, 0.01, fmi2True), fmi2OK, "doStep");
            lib->GetReal(c, r.vr, r.n, cycle == 0 ? first : values);
            same += cycle == 0 || !memcmp(first, values, r.n * sizeof values[0]);
            EXPECT_STATUS(lib->Terminate(c), fmi2OK, "fmi2Terminate");
            lib->FreeInstance(c);
        }
        EXPECT_TRUE(same == CYCLES, "every instantiate/free cycle gives the same outputs");
        fprintf(k->log, "%s: %d instantiate/free cycles | %u identical |\n", lib->identifier, CYCLES, same);
    }
}

static void run_checks(const fmu_set *fmus, const char *out_dir)
{
    char path[PATH_CAPACITY];
    snprintf(path, sizeof path, "%s/checks.log", out_dir);
    checks k = {.edition = fmus->plant.fmi3 ? &FMI3 : &FMI2, .log = fopen(path, "w")};
    if (!k.log) {
        EXPECT_TRUE(false, "open checks.log");
        return;
    }
    const fmi2CallbackFunctions callbacks = {
        .logger = record_message, .allocateMemory = calloc, .freeMemory = free, .componentEnvironment = &k};
    memcpy(&k.callbacks, &callbacks, sizeof callbacks);
    check_instantiation(&k, &fmus->plant);
    check_bad_calls(&k, &fmus->plant, &fmus->controller);
    check_bad_states(&k, &fmus->plant, &fmus->controller);
    check_state_round_trip(&k, &fmus->loop);
    check_instantiate_free_cycles(&k, fmus);
    fclose(k.log);
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: %s ROOT OUT_DIR [SCENARIO.params ...] [--checks]\n", argv[0]);
        return 2;
    }
    static fmu_set fmus;
    char folder[PATH_CAPACITY];
    fmu_lib *libs[] = {&fmus.plant, &fmus.controller, &fmus.loop};
    const char *names[] = {"SpacecraftPlant", "AttitudeController", "AttitudeLoop"};
    for (size_t i = 0; i < FMU_COUNT_OF(libs); i++) {
        snprintf(folder, sizeof folder, "%s/%s", argv[1], names[i]);
        if (!fmu_load(libs[i], folder)) return 1;
    }
    printf("FMI %s, %s: %s %s %s\n", fmus.plant.GetVersion(), fmus.plant.fmi3 ? FMU3_PLATFORM : FMU_PLATFORM,
           fmus.plant.identifier, fmus.controller.identifier, fmus.loop.identifier);
    for (int i = 3; i < argc; i++) {
        if (!strcmp(argv[i], "--checks")) {
            run_checks(&fmus, argv[2]);
        } else if (!run_scenario(&fmus, argv[i], argv[2])) {
            fprintf(stderr, "%s failed\n", argv[i]);
        }
    }
    for (size_t i = 0; i < FMU_COUNT_OF(libs); i++) fmu_unload(libs[i]);
    printf("%u failures\n", harness_failures);
    return harness_failures == 0 ? 0 : 1;
}

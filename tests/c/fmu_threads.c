/* Concurrency (docs/ROBUSTNESS.md, part 8).
 *
 *   fmu_threads [--threads N] [--steps M] [--rounds R] FMU_FOLDER...
 *
 * For each FMU: N instances, instance j running variant j of the scenario
 * (every parameterization / law, frame and option), are first run one
 * after the other, recording every output after every step; then R rounds
 * run the same N instances at once from N threads (released together by a
 * barrier), and finally one round runs the instances of all the FMUs given
 * at once. Every threaded run must be bit-identical to its serial run.
 * Each thread also saves and restores an FMU state and serializes it.
 * Exit status 0 when all runs match, 1 otherwise. */
#include <pthread.h>

#include "harness_common.h"
#include "scenario.h"

unsigned harness_failures = 0;

typedef struct {
    const model_view *view;
    unsigned variant;
    unsigned steps;
    pthread_barrier_t *barrier;
    double *outputs;  /* steps x n_outputs */
    unsigned failures;
    char problem[2400];
} run;

static void *run_instance(void *argument)
{
    run *r = argument;
    const fmu_lib *lib = r->view->lib;
    log_sink sink = {0};
    log_sink_clear(&sink);
    const fmi2CallbackFunctions callbacks = log_sink_callbacks(&sink);
    char name[32];
    snprintf(name, sizeof name, "thread%u", r->variant);
    if (r->barrier) pthread_barrier_wait(r->barrier);
    fmi2Component c = fmu_instantiate(lib, name, &callbacks, r->variant % 2 == 0);
    if (!c) {
        r->failures++;
        snprintf(r->problem, sizeof r->problem, "fmi2Instantiate failed");
        return NULL;
    }
    fmi2Status status = scenario_initialize(r->view, c, r->variant, 0.0);
    double time = 0.0;
    fmi2FMUstate state = NULL;
    for (unsigned i = 0; i < r->steps && status <= fmi2Warning; i++) {
        if (i == r->steps / 3) {
            /* a detour: save, step ahead, serialize, come back */
            size_t size = 0;
            status = lib->GetFMUstate(c, &state);
            if (status == fmi2OK) status = scenario_inputs(r->view, c, r->variant + 1, time);
            if (status == fmi2OK) status = lib->DoStep(c, time, 3 * SCENARIO_STEP, fmi2False);
            if (status == fmi2OK) status = lib->SerializedFMUstateSize(c, state, &size);
            fmi2Byte *blob = malloc(size ? size : 1);
            if (status == fmi2OK) status = lib->SerializeFMUstate(c, state, blob, size);
            if (status == fmi2OK) status = lib->DeSerializeFMUstate(c, blob, size, &state);
            if (status == fmi2OK) status = lib->SetFMUstate(c, state);
            free(blob);
            if (status != fmi2OK) break;
        }
        status = scenario_inputs(r->view, c, r->variant, time);
        if (status == fmi2OK) status = lib->DoStep(c, time, SCENARIO_STEP, fmi2True);
        time += SCENARIO_STEP;
        if (status == fmi2OK) {
            status = lib->GetReal(c, r->view->outputs, r->view->n_outputs, r->outputs + (size_t)i * r->view->n_outputs);
        }
    }
    if (status > fmi2Warning) {
        r->failures++;
        snprintf(r->problem, sizeof r->problem, "%s returned by a call: %s", fmu_status_name(status), sink.last);
    }
    if (state) lib->FreeFMUstate(c, &state);
    lib->Terminate(c);
    lib->FreeInstance(c);
    return NULL;
}

static run *make_runs(const model_view *view, unsigned threads, unsigned steps)
{
    run *runs = calloc(threads, sizeof *runs);
    for (unsigned j = 0; j < threads; j++) {
        runs[j].view = view;
        runs[j].variant = j;
        runs[j].steps = steps;
        runs[j].outputs = calloc((size_t)steps * view->n_outputs, sizeof(double));
    }
    return runs;
}

static void free_runs(run *runs, unsigned threads)
{
    for (unsigned j = 0; j < threads; j++) free(runs[j].outputs);
    free(runs);
}

static unsigned compare(const char *what, const run *expected, const run *got, unsigned threads)
{
    unsigned mismatches = 0;
    for (unsigned j = 0; j < threads; j++) {
        const size_t bytes = (size_t)expected[j].steps * expected[j].view->n_outputs * sizeof(double);
        if (got[j].failures || expected[j].failures) {
            fprintf(stderr, "%s: %s variant %u: %s%s\n", what, got[j].view->lib->identifier, j, expected[j].problem,
                    got[j].problem);
            mismatches++;
        } else if (memcmp(expected[j].outputs, got[j].outputs, bytes) != 0) {
            fprintf(stderr, "%s: %s variant %u: threaded outputs differ from the serial run\n", what,
                    got[j].view->lib->identifier, j);
            mismatches++;
        }
    }
    return mismatches;
}

/* Runs all `runs` (possibly of several FMUs) at once. */
static void run_threaded(run **runs, const unsigned *counts, int n_groups)
{
    unsigned total = 0;
    for (int g = 0; g < n_groups; g++) total += counts[g];
    pthread_barrier_t barrier;
    pthread_barrier_init(&barrier, NULL, total);
    pthread_t *threads = calloc(total, sizeof *threads);
    unsigned k = 0;
    for (int g = 0; g < n_groups; g++) {
        for (unsigned j = 0; j < counts[g]; j++, k++) {
            runs[g][j].barrier = &barrier;
            if (pthread_create(&threads[k], NULL, run_instance, &runs[g][j]) != 0) {
                fprintf(stderr, "pthread_create failed\n");
                exit(2);
            }
        }
    }
    for (unsigned i = 0; i < total; i++) pthread_join(threads[i], NULL);
    pthread_barrier_destroy(&barrier);
    free(threads);
}

int main(int argc, char **argv)
{
    const unsigned threads = (unsigned)option_value(argc, argv, "--threads", 8);
    const unsigned steps = (unsigned)option_value(argc, argv, "--steps", 1000);
    const unsigned rounds = (unsigned)option_value(argc, argv, "--rounds", 3);
    const char *folders[MAX_FOLDERS];
    const int n = positional(argc, argv, folders, MAX_FOLDERS);
    if (n == 0 || threads == 0) {
        fprintf(stderr, "usage: %s [--threads N] [--steps M] [--rounds R] FMU_FOLDER...\n", argv[0]);
        return 2;
    }
    static fmu_lib libs[MAX_FOLDERS];
    model_view views[MAX_FOLDERS];
    run *serial[MAX_FOLDERS], *threaded[MAX_FOLDERS];
    unsigned counts[MAX_FOLDERS];
    for (int i = 0; i < n; i++) {
        if (!fmu_load(&libs[i], folders[i]) || !view_init(&views[i], &libs[i])) return 2;
        counts[i] = threads;
        serial[i] = make_runs(&views[i], threads, steps);
        for (unsigned j = 0; j < threads; j++) run_instance(&serial[i][j]);
    }
    unsigned mismatches = 0;
    for (int i = 0; i < n; i++) {
        for (unsigned round = 0; round < rounds; round++) {
            threaded[i] = make_runs(&views[i], threads, steps);
            run_threaded(&threaded[i], &counts[i], 1);
            mismatches += compare("threaded", serial[i], threaded[i], threads);
            free_runs(threaded[i], threads);
        }
        printf("fmu_threads: %s: %u threads x %u steps, %u rounds: %s\n", libs[i].identifier, threads, steps,
               rounds, mismatches ? "MISMATCH" : "bit-identical to the serial runs");
    }
    if (n > 1) {
        for (int i = 0; i < n; i++) threaded[i] = make_runs(&views[i], threads, steps);
        run_threaded(threaded, counts, n);
        unsigned mixed = 0;
        for (int i = 0; i < n; i++) mixed += compare("mixed", serial[i], threaded[i], threads);
        printf("fmu_threads: all %d FMUs at once, %u threads: %s\n", n, n * threads,
               mixed ? "MISMATCH" : "bit-identical to the serial runs");
        mismatches += mixed;
        for (int i = 0; i < n; i++) free_runs(threaded[i], threads);
    }
    for (int i = 0; i < n; i++) {
        free_runs(serial[i], threads);
        fmu_unload(&libs[i]);
    }
    return mismatches ? 1 : 0;
}

/* Small helpers shared by the C harnesses: checked calls and argument parsing. */
#ifndef HARNESS_COMMON_H
#define HARNESS_COMMON_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmu_loader.h"

extern unsigned harness_failures;

/* FMU folders a harness takes: plant, controller, and the loop in both flavours */
enum { MAX_FOLDERS = 4 };

/* Records a failure (printed) when `status` is worse than `worst_allowed`. */
#define EXPECT_AT_MOST(status, worst_allowed, what)                                                     \
    do {                                                                                                \
        const fmi2Status expect_status_ = (status);                                                     \
        if (expect_status_ > (worst_allowed)) {                                                         \
            harness_failures++;                                                                         \
            fprintf(stderr, "%s:%d: %s returned %s (at most %s expected)\n", __FILE__, __LINE__, (what), \
                    fmu_status_name(expect_status_), fmu_status_name(worst_allowed));                   \
        }                                                                                               \
    } while (0)

#define EXPECT_STATUS(status, expected, what)                                                          \
    do {                                                                                               \
        const fmi2Status expect_status_ = (status);                                                    \
        if (expect_status_ != (expected)) {                                                            \
            harness_failures++;                                                                        \
            fprintf(stderr, "%s:%d: %s returned %s (%s expected)\n", __FILE__, __LINE__, (what),        \
                    fmu_status_name(expect_status_), fmu_status_name(expected));                       \
        }                                                                                              \
    } while (0)

#define EXPECT_TRUE(condition, what)                                                         \
    do {                                                                                     \
        if (!(condition)) {                                                                  \
            harness_failures++;                                                              \
            fprintf(stderr, "%s:%d: %s: %s is false\n", __FILE__, __LINE__, (what), #condition); \
        }                                                                                    \
    } while (0)

/* --name N: the unsigned value following `name` in argv (default otherwise). */
static inline unsigned long option_value(int argc, char **argv, const char *name, unsigned long fallback)
{
    for (int i = 1; i + 1 < argc; i++) {
        if (!strcmp(argv[i], name)) return strtoul(argv[i + 1], NULL, 10);
    }
    return fallback;
}

static inline int option_flag(int argc, char **argv, const char *name)
{
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], name)) return 1;
    }
    return 0;
}

/* The positional arguments (FMU folders): those not starting with "--" and not an option's value. */
static inline int positional(int argc, char **argv, const char **out, int capacity)
{
    int n = 0;
    for (int i = 1; i < argc; i++) {
        if (!strncmp(argv[i], "--", 2)) {
            if (i + 1 < argc && strncmp(argv[i + 1], "--", 2) && strspn(argv[i + 1], "0123456789") == strlen(argv[i + 1])) i++;
            continue;
        }
        if (n < capacity) out[n++] = argv[i];
    }
    return n;
}

#endif

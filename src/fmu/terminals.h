/* A model's terminals: named groups of its variables that an importer
 * connects, or sets, in one step (FMI 3.0 terminalsAndIcons.xml, written by
 * src/fmi3/terminals_and_icons.c). A model lists them in FMU_TERMINALS next
 * to its variable table. A member is a table entry, named by the offset of
 * its field in the model data (FMU_MEMBER(phi): the entry that reads phi, the
 * whole array when phi is one), so no variable name is written twice; the
 * member's name is the variable's name after its last '.' ("Phi" for
 * "plant.Phi"). Description only: the FMI layers never read it. */
#ifndef TERMINALS_H
#define TERMINALS_H

#include <stddef.h>

typedef struct fmu_terminal fmu_terminal;

typedef struct {
    const fmu_terminal *terminals;
    size_t count;
} fmu_terminal_list;

struct fmu_terminal {
    const char *name;
    const char *kind;          /* terminalKind, reverse domain name notation */
    const char *matching_rule; /* "plug": connect by member names, all present; "none": a group, not connected */
    const char *description;
    const size_t *members;     /* offsets of the members' fields in the model data */
    size_t n_members;
    fmu_terminal_list nested;  /* terminals inside this one */
};

/* The model's terminals, defined in its variables file. */
extern const fmu_terminal_list FMU_TERMINALS;

/* The table entry whose value is FIELD of FMU_DATA (its first element, when an array). */
#define FMU_MEMBER(FIELD) offsetof(FMU_DATA, FIELD)

/* A terminal of the members FMU_MEMBER(...), ...; SIGNATURE is its name, kind,
 * matching rule and description (one macro, so that terminals meant to match
 * are declared alike). */
#define FMU_TERMINAL(SIGNATURE, ...) \
    { FMU_TERMINAL_SIGNATURE(SIGNATURE), .members = (const size_t[]){__VA_ARGS__}, \
      .n_members = sizeof((const size_t[]){__VA_ARGS__}) / sizeof(size_t) }
/* A terminal NAME holding only the terminals of the array NESTED. */
#define FMU_NESTING_TERMINAL(NAME, DESC, NESTED) \
    { .name = NAME, .matching_rule = "none", .description = DESC, \
      .nested = { .terminals = NESTED, .count = sizeof(NESTED) / sizeof((NESTED)[0]) } }
#define FMU_TERMINAL_SIGNATURE(...) FMU_TERMINAL_FIELDS(__VA_ARGS__)
#define FMU_TERMINAL_FIELDS(NAME, KIND, RULE, DESC) .name = NAME, .kind = KIND, .matching_rule = RULE, .description = DESC

#endif

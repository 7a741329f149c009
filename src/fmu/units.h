/* The units a variable table may name, with their SI base-unit exponents and
 * display units, for the UnitDefinitions of modelDescription.xml. */
#ifndef UNITS_H
#define UNITS_H

#include <stddef.h>

typedef struct {
    const char *name;
    int kg, m, s, rad;
    const char *display_unit; /* NULL: none */
    double display_factor;    /* display value = factor * value */
} unit_definition;

extern const unit_definition UNIT_DEFINITIONS[];
extern const size_t UNIT_DEFINITION_COUNT;

/* The definition of a unit name, or NULL when the project does not know it. */
const unit_definition *unit_lookup(const char *name);

#endif

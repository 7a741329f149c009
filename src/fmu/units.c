#include "units.h"

#include <string.h>

#define DEGREES_PER_RADIAN 57.295779513082323

const unit_definition UNIT_DEFINITIONS[] = {
    {"1", 0, 0, 0, 0, NULL, 1.0},
    {"s", 0, 0, 1, 0, NULL, 1.0},
    {"1/s", 0, 0, -1, 0, NULL, 1.0},
    {"m", 0, 1, 0, 0, NULL, 1.0},
    {"rad", 0, 0, 0, 1, "deg", DEGREES_PER_RADIAN},
    {"rad/s", 0, 0, -1, 1, "deg/s", DEGREES_PER_RADIAN},
    {"rad/s2", 0, 0, -2, 1, "deg/s2", DEGREES_PER_RADIAN},
    {"rad2/s2", 0, 0, -2, 2, NULL, 1.0},
    {"N.m", 1, 2, -2, 0, NULL, 1.0},
    {"J", 1, 2, -2, 0, NULL, 1.0},
    {"kg.m2", 1, 2, 0, 0, NULL, 1.0},
    {"m3/s2", 0, 3, -2, 0, NULL, 1.0},
};

const size_t UNIT_DEFINITION_COUNT = sizeof UNIT_DEFINITIONS / sizeof UNIT_DEFINITIONS[0];

const unit_definition *unit_lookup(const char *name)
{
    for (size_t i = 0; i < UNIT_DEFINITION_COUNT; i++) {
        if (!strcmp(UNIT_DEFINITIONS[i].name, name)) return &UNIT_DEFINITIONS[i];
    }
    return NULL;
}

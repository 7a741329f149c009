/* The array variables of a table, for editions with arrays (FMI 3.0): the
 * table lists an array as its elements NAME[i] or NAME[i,j] (FMU_VECTOR3,
 * FMU_MATRIX33_DIAGONAL, ...), in row-major order, one after the other, so
 * consecutive entries with the same base name NAME form one array. The value
 * reference of the array is the table index of its first element; a table
 * index inside an array names no variable of such an edition. */
#ifndef ARRAYS_H
#define ARRAYS_H

#include <stdbool.h>

#include "fmu_model.h"

/* The most elements an array may have (a 3x3 matrix); the generator checks it. */
enum { ARRAY_MAX_ELEMENTS = 9, ARRAY_MAX_DIMENSIONS = 2 };

/* The number of table entries of the variable with value reference vr (1 for
 * a scalar), or 0 when vr names no variable (past the table, inside an array). */
size_t array_length(const fmu_model_info *info, size_t vr);

/* The name of the table entry without its index: "J" for "J[2,3]",
 * "der(attitude)" for "der(attitude[1])"; the entry's name when it has none.
 * False when the base name does not fit in size bytes. */
bool array_base_name(const char *name, char *base, size_t size);

/* The sizes of the dimensions of the array of index `vr` of length `length`,
 * from the index of its last element; the number of dimensions (0: a scalar,
 * or an index the table spells wrongly). */
size_t array_dimensions(const fmu_model_info *info, size_t vr, size_t length, size_t sizes[ARRAY_MAX_DIMENSIONS]);

#endif

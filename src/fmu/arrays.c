/* The array variables of a table (arrays.h), found from the entries' names. */
#include "arrays.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The index part "[...]" of a name: its '[' and its ']', or false when there is none. */
static bool index_part(const char *name, const char **open, const char **close)
{
    *open = strrchr(name, '[');
    *close = *open ? strchr(*open, ']') : NULL;
    return *open && *close;
}

bool array_base_name(const char *name, char *base, size_t size)
{
    const char *open, *close;
    if (!index_part(name, &open, &close)) return (size_t)snprintf(base, size, "%s", name) < size;
    return (size_t)snprintf(base, size, "%.*s%s", (int)(open - name), name, close + 1) < size;
}

/* Both names have an index and the same base name. */
static bool same_array(const char *a, const char *b)
{
    const char *open_a, *close_a, *open_b, *close_b;
    if (!index_part(a, &open_a, &close_a) || !index_part(b, &open_b, &close_b)) return false;
    return open_a - a == open_b - b && !strncmp(a, b, (size_t)(open_a - a)) && !strcmp(close_a + 1, close_b + 1);
}

size_t array_length(const fmu_model_info *info, size_t vr)
{
    if (vr >= info->n_variables) return 0;
    const fmu_variable *v = info->variables;
    if (vr > 0 && same_array(v[vr - 1].name, v[vr].name)) return 0;
    size_t length = 1;
    while (vr + length < info->n_variables && same_array(v[vr].name, v[vr + length].name)) length++;
    return length;
}

size_t array_dimensions(const fmu_model_info *info, size_t vr, size_t length, size_t sizes[ARRAY_MAX_DIMENSIONS])
{
    const char *open, *close;
    if (!index_part(info->variables[vr + length - 1].name, &open, &close)) return 0;
    size_t n = 0;
    for (const char *p = open + 1; p < close && n < ARRAY_MAX_DIMENSIONS; n++) {
        char *end;
        const long size = strtol(p, &end, 10);
        if (end == p || size < 1 || (*end != ',' && end != close)) return 0;
        sizes[n] = (size_t)size;
        p = end + 1;
    }
    return n;
}

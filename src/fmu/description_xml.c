/* The parts of modelDescription.xml every FMI edition writes alike, for the
 * build-time generators (src/fmi2/model_description.c, src/fmi3/model_description.c). */
#include "description_xml.h"

#include <string.h>

#include "log_categories.h"
#include "units.h"

void attribute(FILE *out, const char *name, const char *value)
{
    fprintf(out, " %s=\"", name);
    write_escaped(out, value);
    fputc('"', out);
}

/* The 1-based index of the state of derivative v, or 0. */
size_t state_of(const fmu_model_info *info, const fmu_variable *v)
{
    for (size_t j = 0; j < info->n_variables; j++) {
        const fmu_variable *state = &info->variables[j];
        if (state->role == FMU_STATE && state->offset == v->state_offset) return j + 1;
    }
    return 0;
}

/* The 1-based index of the one derivative of state i, or 0 (none, or several). */
static size_t derivative_of(const fmu_model_info *info, size_t i)
{
    size_t found = 0, count = 0;
    for (size_t j = 0; j < info->n_variables; j++) {
        const fmu_variable *v = &info->variables[j];
        if (v->role == FMU_DERIVATIVE && v->state_offset == info->variables[i].offset) {
            found = j + 1;
            count++;
        }
    }
    return count == 1 ? found : 0;
}

bool check_table(const fmu_model_info *info)
{
    bool ok = true;
    for (size_t i = 0; i < info->n_variables; i++) {
        const fmu_variable *v = &info->variables[i];
        for (size_t j = 0; j < i; j++) {
            if (!strcmp(v->name, info->variables[j].name)) {
                fprintf(stderr, "%s: variable %s is declared twice\n", info->model_identifier, v->name);
                ok = false;
            }
        }
        if (v->type == FMU_REAL) {
            const unit_definition *unit = v->unit ? unit_lookup(v->unit) : NULL;
            if (!unit) {
                fprintf(stderr, "%s: variable %s has unknown unit '%s'\n", info->model_identifier, v->name,
                        v->unit ? v->unit : "(none)");
                ok = false;
            } else if (v->display_unit && (!unit->display_unit || strcmp(unit->display_unit, v->display_unit))) {
                fprintf(stderr, "%s: variable %s: unit %s has no display unit %s\n", info->model_identifier,
                        v->name, v->unit, v->display_unit);
                ok = false;
            }
        }
        if (v->type == FMU_ENUMERATION && !v->enum_type) {
            fprintf(stderr, "%s: enumeration %s has no type\n", info->model_identifier, v->name);
            ok = false;
        }
        if (v->role == FMU_STATE && derivative_of(info, i) == 0) {
            fprintf(stderr, "%s: state %s has not exactly one derivative\n", info->model_identifier, v->name);
            ok = false;
        }
        if (v->role == FMU_DERIVATIVE && state_of(info, v) == 0) {
            fprintf(stderr, "%s: derivative %s has no state\n", info->model_identifier, v->name);
            ok = false;
        }
        if (v->role != FMU_ALGEBRAIC && (v->type != FMU_REAL || (v->causality != FMU_LOCAL &&
                                                                 v->causality != FMU_OUTPUT))) {
            fprintf(stderr, "%s: %s: states and derivatives are Real outputs or locals\n", info->model_identifier,
                    v->name);
            ok = false;
        }
    }
    return ok;
}

static bool unit_used(const fmu_model_info *info, const char *unit)
{
    for (size_t i = 0; i < info->n_variables; i++) {
        if (info->variables[i].type == FMU_REAL && !strcmp(info->variables[i].unit, unit)) return true;
    }
    return false;
}

void write_units(FILE *out, const fmu_model_info *info)
{
    fputs("  <UnitDefinitions>\n", out);
    for (size_t i = 0; i < UNIT_DEFINITION_COUNT; i++) {
        const unit_definition *u = &UNIT_DEFINITIONS[i];
        if (!unit_used(info, u->name)) continue;
        fprintf(out, "    <Unit name=\"%s\">\n      <BaseUnit", u->name);
        if (u->kg) fprintf(out, " kg=\"%d\"", u->kg);
        if (u->m) fprintf(out, " m=\"%d\"", u->m);
        if (u->s) fprintf(out, " s=\"%d\"", u->s);
        if (u->rad) fprintf(out, " rad=\"%d\"", u->rad);
        fputs("/>\n", out);
        if (u->display_unit) {
            fprintf(out, "      <DisplayUnit name=\"%s\" factor=\"%.17g\"/>\n", u->display_unit, u->display_factor);
        }
        fputs("    </Unit>\n", out);
    }
    fputs("  </UnitDefinitions>\n", out);
}

bool is_known(const fmu_variable *v)
{
    return v->causality == FMU_INPUT || v->role == FMU_STATE;
}

void write_log_categories_and_experiment(FILE *out, const fmu_model_info *info)
{
    fputs("  <LogCategories>\n", out);
    for (int i = 0; i < LOG_CATEGORY_COUNT; i++) {
        fputs("    <Category", out);
        attribute(out, "name", LOG_CATEGORY_NAMES[i]);
        attribute(out, "description", LOG_CATEGORY_DESCRIPTIONS[i]);
        fputs("/>\n", out);
    }
    fputs("  </LogCategories>\n", out);
    fprintf(out, "  <DefaultExperiment startTime=\"0\" stopTime=\"%.17g\" stepSize=\"%.17g\"/>\n",
            info->default_stop_time, info->default_step_size);
}

void write_enumeration_types(FILE *out, const fmu_model_info *info, const char *element, const char *inner)
{
    if (info->n_enum_types == 0) return;
    const char *item_indent = inner ? "        " : "      ";
    fputs("  <TypeDefinitions>\n", out);
    for (size_t i = 0; i < info->n_enum_types; i++) {
        const fmu_enum_type *e = info->enum_types[i];
        fprintf(out, "    <%s", element);
        attribute(out, "name", e->name);
        attribute(out, "description", e->description);
        fputs(">\n", out);
        if (inner) fprintf(out, "      <%s>\n", inner);
        for (size_t k = 0; k < e->n_items; k++) {
            fprintf(out, "%s<Item", item_indent);
            attribute(out, "name", e->items[k]);
            fprintf(out, " value=\"%zu\"", k + 1);
            attribute(out, "description", e->item_descriptions[k]);
            fputs("/>\n", out);
        }
        if (inner) fprintf(out, "      </%s>\n", inner);
        fprintf(out, "    </%s>\n", element);
    }
    fputs("  </TypeDefinitions>\n", out);
}

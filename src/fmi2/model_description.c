/* Build-time host program: writes modelDescription.xml from a model's
 * variable table, the same table the FMU's get/set dispatch uses.
 *
 *   model_description [--integer-enumerations] OUTPUT.xml SOURCE_FILE...
 *
 * With --integer-enumerations every Enumeration is declared an Integer with its
 * range, the items named in its description: the flavour for importers that cannot
 * set Enumerations (libcosim, Ecos, INTO-CPS Maestro). The binary is the same, since
 * FMI 2.0 reads and writes Enumerations with fmi2Get/SetInteger.
 *
 * Causality fixes variability and initial: parameters are fixed and exact,
 * inputs continuous with a start value, outputs continuous and calculated.
 * The program fails (and so the build) on a table it cannot describe. */
#include <stdbool.h>
#include <stdio.h>
#include <string.h>

#include "fmu_model.h"
#include "log_categories.h"
#include "units.h"

static void write_escaped(FILE *out, const char *text)
{
    for (; *text; text++) {
        switch (*text) {
        case '&': fputs("&amp;", out); break;
        case '<': fputs("&lt;", out); break;
        case '>': fputs("&gt;", out); break;
        case '"': fputs("&quot;", out); break;
        default: fputc(*text, out);
        }
    }
}

static void attribute(FILE *out, const char *name, const char *value)
{
    fprintf(out, " %s=\"", name);
    write_escaped(out, value);
    fputc('"', out);
}

static bool check_table(const fmu_model_info *info)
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

static void write_units(FILE *out, const fmu_model_info *info)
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

static void write_types(FILE *out, const fmu_model_info *info, bool integer_enumerations)
{
    if (integer_enumerations || info->n_enum_types == 0) return;
    fputs("  <TypeDefinitions>\n", out);
    for (size_t i = 0; i < info->n_enum_types; i++) {
        const fmu_enum_type *e = info->enum_types[i];
        fputs("    <SimpleType", out);
        attribute(out, "name", e->name);
        attribute(out, "description", e->description);
        fputs(">\n      <Enumeration>\n", out);
        for (size_t k = 0; k < e->n_items; k++) {
            fputs("        <Item", out);
            attribute(out, "name", e->items[k]);
            fprintf(out, " value=\"%zu\"", k + 1);
            attribute(out, "description", e->item_descriptions[k]);
            fputs("/>\n", out);
        }
        fputs("      </Enumeration>\n    </SimpleType>\n", out);
    }
    fputs("  </TypeDefinitions>\n", out);
}

/* The description, with the items of an enumeration declared as an Integer. */
static void write_description(FILE *out, const fmu_variable *v, bool integer_enumerations)
{
    fputs(" description=\"", out);
    write_escaped(out, v->description);
    if (integer_enumerations && v->type == FMU_ENUMERATION) {
        for (size_t k = 0; k < v->enum_type->n_items; k++) {
            fprintf(out, "%s%zu = ", k == 0 ? " (" : ", ", k + 1);
            write_escaped(out, v->enum_type->items[k]);
        }
        fputc(')', out);
    }
    fputc('"', out);
}

static void write_variable(FILE *out, const fmu_variable *v, size_t vr, bool integer_enumerations)
{
    static const char *const causality[] = {"parameter", "input", "output"};
    static const char *const variability[] = {"fixed", "continuous", "continuous"};
    fputs("    <ScalarVariable", out);
    attribute(out, "name", v->name);
    fprintf(out, " valueReference=\"%zu\"", vr);
    write_description(out, v, integer_enumerations);
    fprintf(out, " causality=\"%s\"", causality[v->causality]);
    const bool discrete = v->type != FMU_REAL;
    fprintf(out, " variability=\"%s\"", discrete && v->causality != FMU_PARAMETER ? "discrete"
                                                                                   : variability[v->causality]);
    if (v->causality == FMU_PARAMETER) fputs(" initial=\"exact\"", out);
    if (v->causality == FMU_OUTPUT) fputs(" initial=\"calculated\"", out);
    fputs(">\n      ", out);
    const bool has_start = v->causality != FMU_OUTPUT;
    switch (v->type) {
    case FMU_REAL:
        fputs("<Real", out);
        attribute(out, "unit", v->unit);
        if (v->display_unit) attribute(out, "displayUnit", v->display_unit);
        if (has_start) fprintf(out, " start=\"%.17g\"", v->start);
        break;
    case FMU_INTEGER:
        fputs("<Integer", out);
        if (has_start) fprintf(out, " start=\"%d\"", (int)v->start);
        break;
    case FMU_BOOLEAN:
        fputs("<Boolean", out);
        if (has_start) fprintf(out, " start=\"%s\"", v->start != 0.0 ? "true" : "false");
        break;
    case FMU_ENUMERATION:
        if (integer_enumerations) {
            fprintf(out, "<Integer min=\"1\" max=\"%zu\"", v->enum_type->n_items);
        } else {
            fputs("<Enumeration", out);
            attribute(out, "declaredType", v->enum_type->name);
        }
        if (has_start) fprintf(out, " start=\"%d\"", (int)v->start);
        break;
    }
    fputs("/>\n    </ScalarVariable>\n", out);
}

/* The dependencies attribute of an unknown: the inputs of the groups v depends on
 * directly and, with parameters, every parameter. */
static void write_dependencies(FILE *out, const fmu_model_info *info, const fmu_variable *v, bool parameters)
{
    fputs(" dependencies=\"", out);
    const char *separator = "";
    for (size_t j = 0; j < info->n_variables; j++) {
        const fmu_variable *known = &info->variables[j];
        if ((known->causality == FMU_INPUT && (known->input_group & v->depends_on)) ||
            (parameters && known->causality == FMU_PARAMETER)) {
            fprintf(out, "%s%zu", separator, j + 1);
            separator = " ";
        }
    }
    fputc('"', out);
}

/* Outputs list the inputs they depend on directly. The initial unknowns (the
 * outputs) depend on the same inputs and on the parameters (initial="exact", knowns
 * of Initialization Mode too), from which the initial state is computed: listed,
 * since an absent attribute means "every known", every input included, which
 * importers read as an algebraic loop (OMSimulator did). */
static void write_structure(FILE *out, const fmu_model_info *info)
{
    fputs("  <ModelStructure>\n    <Outputs>\n", out);
    for (size_t i = 0; i < info->n_variables; i++) {
        if (info->variables[i].causality != FMU_OUTPUT) continue;
        fprintf(out, "      <Unknown index=\"%zu\"", i + 1);
        write_dependencies(out, info, &info->variables[i], false);
        fputs("/>\n", out);
    }
    fputs("    </Outputs>\n    <InitialUnknowns>\n", out);
    for (size_t i = 0; i < info->n_variables; i++) {
        if (info->variables[i].causality != FMU_OUTPUT) continue;
        fprintf(out, "      <Unknown index=\"%zu\"", i + 1);
        write_dependencies(out, info, &info->variables[i], true);
        fputs("/>\n", out);
    }
    fputs("    </InitialUnknowns>\n  </ModelStructure>\n", out);
}

static void write_model_description(FILE *out, const fmu_model_info *info, bool integer_enumerations,
                                    int n_sources, char **sources)
{
    fputs("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription fmiVersion=\"2.0\"", out);
    attribute(out, "modelName", info->model_identifier);
    attribute(out, "guid", info->guid);
    attribute(out, "description", info->description);
    fputs(" generationTool=\"attitude-fmu model_description\" variableNamingConvention=\"structured\""
          " numberOfEventIndicators=\"0\">\n", out);
    fputs("  <CoSimulation", out);
    attribute(out, "modelIdentifier", info->model_identifier);
    fputs(" needsExecutionTool=\"false\" canHandleVariableCommunicationStepSize=\"true\""
          " canInterpolateInputs=\"false\" maxOutputDerivativeOrder=\"0\" canRunAsynchronuously=\"false\""
          " canBeInstantiatedOnlyOncePerProcess=\"false\" canNotUseMemoryManagementFunctions=\"true\""
          " canGetAndSetFMUstate=\"true\" canSerializeFMUstate=\"true\""
          " providesDirectionalDerivative=\"false\">\n    <SourceFiles>\n", out);
    for (int i = 0; i < n_sources; i++) {
        fputs("      <File", out);
        attribute(out, "name", sources[i]);
        fputs("/>\n", out);
    }
    fputs("    </SourceFiles>\n  </CoSimulation>\n", out);
    write_units(out, info);
    write_types(out, info, integer_enumerations);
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
    fputs("  <ModelVariables>\n", out);
    for (size_t i = 0; i < info->n_variables; i++) write_variable(out, &info->variables[i], i, integer_enumerations);
    fputs("  </ModelVariables>\n", out);
    write_structure(out, info);
    fputs("</fmiModelDescription>\n", out);
}

int main(int argc, char **argv)
{
    const bool integer_enumerations = argc > 1 && !strcmp(argv[1], "--integer-enumerations");
    const int first = integer_enumerations ? 2 : 1;
    if (argc <= first) {
        fprintf(stderr, "usage: %s [--integer-enumerations] OUTPUT.xml [SOURCE_FILE...]\n", argv[0]);
        return 2;
    }
    if (!check_table(&FMU_MODEL_INFO)) return 1;
    FILE *out = fopen(argv[first], "w");
    if (!out) {
        perror(argv[first]);
        return 1;
    }
    write_model_description(out, &FMU_MODEL_INFO, integer_enumerations, argc - first - 1, argv + first + 1);
    return fclose(out) == 0 ? 0 : 1;
}

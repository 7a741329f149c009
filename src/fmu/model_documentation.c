/* Build-time host program: writes the FMU's documentation/index.html (FMI 2.0
 * section 2.1) from a model's variable table, the table modelDescription.xml
 * and the get/set dispatch come from, around the model's hand-written text.
 *
 *   model_documentation OUTPUT.html PLATFORMS PROJECT_LINK FRAGMENT.html...
 *
 * PLATFORMS: the binaries the FMU carries, e.g. "linux64 win64". PROJECT_LINK:
 * where the page links to the project. Each FRAGMENT is XHTML (sections with the
 * equations, the singularity policy, how to connect), copied as it is between the
 * header and the generated tables of parameters, inputs and outputs. The page is
 * XHTML: well formed as XML, so tests parse it strictly. */
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmu_model.h"
#include "units.h"
#include "xml_text.h"

/* The shortest %g form of value that reads back to the same double; whole
 * numbers below 1e6 without an exponent. */
static void write_number(FILE *out, double value)
{
    char text[32];
    for (int digits = 1; digits <= 17; digits++) {
        snprintf(text, sizeof text, "%.*g", digits, value);
        if (strtod(text, NULL) == value) break;
    }
    if (strchr(text, 'e') && value == floor(value) && fabs(value) < 1e6) snprintf(text, sizeof text, "%.0f", value);
    fputs(text, out);
}

static void element(FILE *out, const char *tag, const char *text)
{
    fprintf(out, "<%s>", tag);
    write_escaped(out, text);
    fprintf(out, "</%s>", tag);
}

/* The start value with its unit, and in the display unit when there is one. */
static void write_start(FILE *out, const fmu_variable *v)
{
    switch (v->type) {
    case FMU_REAL: {
        write_number(out, v->start);
        if (strcmp(v->unit, "1")) fprintf(out, " %s", v->unit);
        const unit_definition *unit = unit_lookup(v->unit);
        if (v->display_unit && unit && unit->display_unit && v->start != 0.0) {
            fputs(" (", out);
            write_number(out, v->start * unit->display_factor);
            fprintf(out, " %s)", unit->display_unit);
        }
        break;
    }
    case FMU_INTEGER: fprintf(out, "%d", (int)v->start); break;
    case FMU_BOOLEAN: fputs(v->start != 0.0 ? "true" : "false", out); break;
    case FMU_ENUMERATION:
        write_escaped(out, v->enum_type->items[(int)v->start - 1]);
        fprintf(out, " (%d)", (int)v->start);
        break;
    }
}

static const char *type_name(const fmu_variable *v)
{
    static const char *const names[] = {"Real", "Integer", "Boolean", "Enumeration"};
    return v->type == FMU_ENUMERATION ? v->enum_type->name : names[v->type];
}

static void write_variables(FILE *out, const fmu_model_info *info, fmu_causality causality, const char *title)
{
    static const char *const columns[][2] = {
        [FMU_PARAMETER] = {"default", "parameter"}, [FMU_INPUT] = {"start", "input"}, [FMU_OUTPUT] = {"", "output"},
        [FMU_LOCAL] = {"", "local"}};
    size_t count = 0;
    for (size_t i = 0; i < info->n_variables; i++) count += info->variables[i].causality == causality;
    if (count == 0) return;
    fprintf(out, "<h2 id=\"%ss\">", columns[causality][1]);
    write_escaped(out, title);
    fprintf(out, " (%zu)</h2>\n<table>\n<tr><th>name</th><th>type</th><th>unit</th>", count);
    const bool has_start = causality == FMU_PARAMETER || causality == FMU_INPUT;
    if (has_start) fprintf(out, "<th>%s</th>", columns[causality][0]);
    fputs("<th>description</th><th>value reference</th></tr>\n", out);
    for (size_t i = 0; i < info->n_variables; i++) {
        const fmu_variable *v = &info->variables[i];
        if (v->causality != causality) continue;
        fputs("<tr><td><code>", out);
        write_escaped(out, v->name);
        fputs("</code></td>", out);
        element(out, "td", type_name(v));
        element(out, "td", v->type == FMU_REAL ? v->unit : "");
        if (has_start) {
            fputs("<td>", out);
            write_start(out, v);
            fputs("</td>", out);
        }
        element(out, "td", v->description);
        fprintf(out, "<td>%zu</td></tr>\n", i);
    }
    fputs("</table>\n", out);
}

static void write_enumerations(FILE *out, const fmu_model_info *info)
{
    if (info->n_enum_types == 0) return;
    fputs("<h2 id=\"enumerations\">Enumerations</h2>\n<p>Set with <code>fmi2SetInteger</code>; the "
          "<code>integer-enumerations</code> flavour of this FMU declares them Integer.</p>\n", out);
    for (size_t i = 0; i < info->n_enum_types; i++) {
        const fmu_enum_type *e = info->enum_types[i];
        fputs("<table>\n<tr><th colspan=\"3\">", out);
        write_escaped(out, e->name);
        fputs(": ", out);
        write_escaped(out, e->description);
        fputs("</th></tr>\n", out);
        for (size_t k = 0; k < e->n_items; k++) {
            fprintf(out, "<tr><td>%zu</td><td><code>", k + 1);
            write_escaped(out, e->items[k]);
            fputs("</code></td>", out);
            element(out, "td", e->item_descriptions[k]);
            fputs("</tr>\n", out);
        }
        fputs("</table>\n", out);
    }
}

static bool copy_fragment(FILE *out, const char *path)
{
    FILE *in = fopen(path, "rb");
    if (!in) {
        perror(path);
        return false;
    }
    char buffer[4096];
    size_t n;
    while ((n = fread(buffer, 1, sizeof buffer, in)) > 0) fwrite(buffer, 1, n, out);
    fclose(in);
    return true;
}

static const char STYLE[] =
    "body{font-family:sans-serif;max-width:60em;margin:1em auto;padding:0 1em;line-height:1.4}"
    "table{border-collapse:collapse;margin:0.5em 0 1em}td,th{border:1px solid #bbb;padding:0.2em 0.5em;"
    "text-align:left;vertical-align:top}th{background:#eee}code{font-size:95%}"
    ".equation{font-family:serif;font-size:110%;margin:0.3em 2em}";

static bool write_page(FILE *out, const fmu_model_info *info, const char *platforms, const char *project,
                       int n_fragments, char **fragments)
{
    fputs("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!DOCTYPE html>\n"
          "<html xmlns=\"http://www.w3.org/1999/xhtml\" lang=\"en\" xml:lang=\"en\">\n<head>\n"
          "<meta charset=\"UTF-8\"/>\n", out);
    element(out, "title", info->model_identifier);
    fprintf(out, "\n<style>%s</style>\n</head>\n<body>\n", STYLE);
    element(out, "h1", info->model_identifier);
    fputs("\n<p>", out);
    write_escaped(out, info->description);
    fputs(".</p>\n<p>FMI 2.0 FMU (co-simulation and model exchange); binaries: ", out);
    write_escaped(out, platforms);
    fputs(" (other platforms: compile <code>sources/</code>, see the project). GUID <code>", out);
    write_escaped(out, info->guid);
    fputs("</code>. Default experiment: 0 to ", out);
    write_number(out, info->default_stop_time);
    fputs(" s, step ", out);
    write_number(out, info->default_step_size);
    fputs(" s. SI units throughout; angles in rad, shown in deg where a display unit is given.</p>\n"
          "<p>Project: <a href=\"", out);
    write_escaped(out, project);
    fputs("\">attitude-fmu README</a>; equation numbers (n) are those of Volosov &amp; Shevchenko (2021), "
          "<i>Mathematical models of angular motion of spacecraft and their use in attitude control "
          "problems</i>.</p>\n", out);
    for (int i = 0; i < n_fragments; i++) {
        if (!copy_fragment(out, fragments[i])) return false;
    }
    write_variables(out, info, FMU_PARAMETER, "Parameters");
    write_variables(out, info, FMU_INPUT, "Inputs");
    write_variables(out, info, FMU_OUTPUT, "Outputs");
    write_variables(out, info, FMU_LOCAL, "Continuous states and their derivatives (model exchange)");
    write_enumerations(out, info);
    fputs("</body>\n</html>\n", out);
    return true;
}

int main(int argc, char **argv)
{
    if (argc < 5) {
        fprintf(stderr, "usage: %s OUTPUT.html PLATFORMS PROJECT_LINK FRAGMENT.html...\n", argv[0]);
        return 2;
    }
    FILE *out = fopen(argv[1], "w");
    if (!out) {
        perror(argv[1]);
        return 1;
    }
    const bool written = write_page(out, &FMU_MODEL_INFO, argv[2], argv[3], argc - 4, argv + 4);
    return fclose(out) == 0 && written ? 0 : 1;
}

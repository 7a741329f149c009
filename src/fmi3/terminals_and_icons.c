/* Build-time host program: writes the FMI 3.0 terminalsAndIcons.xml of a model
 * from its terminal table (FMU_TERMINALS, terminals.h) and its variable table.
 *
 *   terminals_and_icons TERMINALS_AND_ICONS.xml
 *
 * Every member becomes a <TerminalMemberVariable> of variableKind "signal"
 * (connected members are meant to be equal: an input takes the output, a
 * parameter is propagated), its variableName the FMI 3.0 variable (an array
 * whole, as model_description.c names it), its memberName that name after its
 * last '.'. <GraphicalRepresentation> places the FMU's icon,
 * terminalsAndIcons/icon.png, on the default coordinate system, a terminal
 * of inputs on its left edge, one of outputs on its right (input.png,
 * output.png; scripts/draw_icon.py draws them, those this file names). The program
 * fails (and so the build) on a member that is no variable of the 3.0 edition
 * (no table entry reads its field, or one inside an array), a local (a signal
 * is an input, an output or a parameter), a member name twice in a terminal,
 * a terminal name twice among its siblings, or a terminal without members and
 * nested terminals. */
#include <stdbool.h>
#include <stdio.h>
#include <string.h>

#include "arrays.h"
#include "description_xml.h"
#include "terminals.h"

enum { NAME_CAPACITY = 128 };

/* The table index of the variable whose value is at offset, or n_variables:
 * none, or the entry is inside an array. */
static size_t member_variable(const fmu_model_info *info, size_t offset)
{
    for (size_t vr = 0; vr < info->n_variables; vr++) {
        if (info->variables[vr].offset == offset) return array_length(info, vr) > 0 ? vr : info->n_variables;
    }
    return info->n_variables;
}

/* The variable's 3.0 name into name[NAME_CAPACITY], and its member name (after the last '.'). */
static const char *member_name(const fmu_variable *v, char name[NAME_CAPACITY])
{
    if (!array_base_name(v->name, name, NAME_CAPACITY)) return NULL;
    const char *dot = strrchr(name, '.');
    return dot ? dot + 1 : name;
}

static bool check_terminals(const fmu_model_info *info, const fmu_terminal_list *list, const char *parent)
{
    bool ok = true;
    for (size_t t = 0; t < list->count; t++) {
        const fmu_terminal *terminal = &list->terminals[t];
        for (size_t s = 0; s < t; s++) {
            if (!strcmp(list->terminals[s].name, terminal->name)) {
                fprintf(stderr, "%s: terminal %s%s is declared twice\n", info->model_identifier, parent,
                        terminal->name);
                ok = false;
            }
        }
        if (terminal->n_members == 0 && terminal->nested.count == 0) {
            fprintf(stderr, "%s: terminal %s%s has no members\n", info->model_identifier, parent, terminal->name);
            ok = false;
        }
        for (size_t m = 0; m < terminal->n_members; m++) {
            const size_t vr = member_variable(info, terminal->members[m]);
            if (vr == info->n_variables) {
                fprintf(stderr, "%s: member %zu of terminal %s%s is no variable (offset %zu)\n",
                        info->model_identifier, m + 1, parent, terminal->name, terminal->members[m]);
                ok = false;
                continue;
            }
            const fmu_variable *v = &info->variables[vr];
            char name[NAME_CAPACITY], other_name[NAME_CAPACITY];
            const char *member = member_name(v, name);
            if (!member || v->causality == FMU_LOCAL) {
                fprintf(stderr, "%s: %s in terminal %s%s is %s\n", info->model_identifier, v->name, parent,
                        terminal->name, member ? "a local, no signal" : "too long a name");
                ok = false;
                continue;
            }
            for (size_t n = 0; n < m; n++) {
                const size_t other = member_variable(info, terminal->members[n]);
                if (other < info->n_variables && !strcmp(member_name(&info->variables[other], other_name), member)) {
                    fprintf(stderr, "%s: member %s is twice in terminal %s%s\n", info->model_identifier, member,
                            parent, terminal->name);
                    ok = false;
                }
            }
        }
        char path[NAME_CAPACITY];
        snprintf(path, sizeof path, "%s%s.", parent, terminal->name);
        ok = check_terminals(info, &terminal->nested, path) && ok;
    }
    return ok;
}

/* Where a terminal is drawn: a terminal of inputs on the icon's left edge
 * (SIDE_INPUT), one of outputs on its right (SIDE_OUTPUT), others not. */
typedef enum { SIDE_NONE, SIDE_INPUT, SIDE_OUTPUT } terminal_side;

static terminal_side side_of(const fmu_model_info *info, const fmu_terminal *terminal)
{
    bool inputs = terminal->n_members > 0, outputs = terminal->n_members > 0;
    for (size_t m = 0; m < terminal->n_members; m++) {
        const fmu_causality causality = info->variables[member_variable(info, terminal->members[m])].causality;
        inputs = inputs && causality == FMU_INPUT;
        outputs = outputs && causality == FMU_OUTPUT;
    }
    return inputs ? SIDE_INPUT : outputs ? SIDE_OUTPUT : SIDE_NONE;
}

/* How many terminals of the tree `list` are drawn on each side. */
static void count_sides(const fmu_model_info *info, const fmu_terminal_list *list, size_t on_side[3])
{
    for (size_t t = 0; t < list->count; t++) {
        on_side[side_of(info, &list->terminals[t])]++;
        count_sides(info, &list->terminals[t].nested, on_side);
    }
}

/* Where the terminals go: how many on each side, how many placed so far. */
typedef struct {
    size_t on_side[3];
    size_t placed[3];
} placement;

/* <TerminalGraphicalRepresentation> of the next terminal on `side`: a 20 x 20
 * square outside the icon's edge (-100..100), the terminals of a side, nested
 * ones too, spread evenly along it in the order of the file, drawn as
 * input.png or output.png. */
static void write_terminal_graphics(FILE *out, terminal_side side, placement *places, int depth)
{
    const size_t index = places->placed[side]++;
    const double y = 100.0 - 200.0 * ((double)index + 0.5) / (double)places->on_side[side];
    const double x = side == SIDE_INPUT ? -120.0 : 100.0;
    fprintf(out, "%*s<TerminalGraphicalRepresentation x1=\"%g\" y1=\"%g\" x2=\"%g\" y2=\"%g\" iconBaseName=\"%s\""
                 " defaultConnectionColor=\"0 0 127\"/>\n",
            2 * depth, "", x, y - 10.0, x + 20.0, y + 10.0, side == SIDE_INPUT ? "input" : "output");
}

static void write_terminals(FILE *out, const fmu_model_info *info, const fmu_terminal_list *list, int depth,
                            placement *places)
{
    for (size_t t = 0; t < list->count; t++) {
        const fmu_terminal *terminal = &list->terminals[t];
        fprintf(out, "%*s<Terminal", 2 * depth, "");
        attribute(out, "name", terminal->name);
        attribute(out, "matchingRule", terminal->matching_rule);
        if (terminal->kind) attribute(out, "terminalKind", terminal->kind);
        attribute(out, "description", terminal->description);
        fputs(">\n", out);
        for (size_t m = 0; m < terminal->n_members; m++) {
            char name[NAME_CAPACITY];
            const fmu_variable *v = &info->variables[member_variable(info, terminal->members[m])];
            const char *member = member_name(v, name);
            fprintf(out, "%*s<TerminalMemberVariable", 2 * depth + 2, "");
            attribute(out, "variableName", name);
            attribute(out, "memberName", member);
            fputs(" variableKind=\"signal\"/>\n", out);
        }
        write_terminals(out, info, &terminal->nested, depth + 1, places);
        const terminal_side side = side_of(info, terminal);
        if (side != SIDE_NONE) write_terminal_graphics(out, side, places, depth + 1);
        fprintf(out, "%*s</Terminal>\n", 2 * depth, "");
    }
}

static void write_terminals_and_icons(FILE *out, const fmu_model_info *info, const fmu_terminal_list *terminals)
{
    fputs("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiTerminalsAndIcons fmiVersion=\"3.0\">\n"
          "  <GraphicalRepresentation>\n"
          "    <CoordinateSystem x1=\"-100\" y1=\"-100\" x2=\"100\" y2=\"100\" suggestedScalingFactorTo_mm=\"0.1\"/>\n"
          "    <Icon x1=\"-100\" y1=\"-100\" x2=\"100\" y2=\"100\"/>\n"
          "  </GraphicalRepresentation>\n  <Terminals>\n", out);
    placement places = {{0}, {0}};
    count_sides(info, terminals, places.on_side);
    write_terminals(out, info, terminals, 2, &places);
    fputs("  </Terminals>\n</fmiTerminalsAndIcons>\n", out);
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: %s TERMINALS_AND_ICONS.xml\n", argv[0]);
        return 2;
    }
    if (!check_terminals(&FMU_MODEL_INFO, &FMU_TERMINALS, "")) return 1;
    FILE *out = fopen(argv[1], "w");
    if (!out) {
        perror(argv[1]);
        return 1;
    }
    write_terminals_and_icons(out, &FMU_MODEL_INFO, &FMU_TERMINALS);
    return fclose(out) == 0 ? 0 : 1;
}

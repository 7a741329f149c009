/* What the modelDescription.xml generators of every FMI edition share (with
 * xml_text.h's escaping): the checks of a variable table, the unit definitions, the log
 * categories and the default experiment. Build-time host code only. */
#ifndef DESCRIPTION_XML_H
#define DESCRIPTION_XML_H

#include <stdbool.h>
#include <stdio.h>

#include "fmu_model.h"
#include "xml_text.h"

/* ` name="value"`, value escaped */
void attribute(FILE *out, const char *name, const char *value);

/* The 1-based table index of the state of derivative v, or 0. */
size_t state_of(const fmu_model_info *info, const fmu_variable *v);

/* False, after printing every problem to stderr, when the table cannot be
 * described: a name twice, an unknown unit or display unit, an enumeration
 * without type, a state without exactly one derivative, and the like. */
bool check_table(const fmu_model_info *info);

/* <UnitDefinitions> of the units the table uses. */
void write_units(FILE *out, const fmu_model_info *info);

/* <TypeDefinitions> of the table's enumeration types (none: nothing), each an
 * <element> holding its items, inside an <inner> element when inner is not NULL. */
void write_enumeration_types(FILE *out, const fmu_model_info *info, const char *element, const char *inner);

/* An input or a continuous state: a known of ModelStructure. */
bool is_known(const fmu_variable *v);

/* <LogCategories> and <DefaultExperiment>. */
void write_log_categories_and_experiment(FILE *out, const fmu_model_info *info);

#endif

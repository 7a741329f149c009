#include "log_categories.h"

const char *const LOG_CATEGORY_NAMES[LOG_CATEGORY_COUNT] = {
    "logStatusWarning", "logStatusDiscard", "logStatusError", "logDebug",
};

const char *const LOG_CATEGORY_DESCRIPTIONS[LOG_CATEGORY_COUNT] = {
    "calls that returned fmi2Warning (always logged)",
    "calls that returned fmi2Discard (always logged)",
    "calls that returned fmi2Error (always logged)",
    "call trace and model details (with loggingOn only)",
};

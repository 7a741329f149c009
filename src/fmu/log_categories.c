#include "log_categories.h"

const char *const LOG_CATEGORY_NAMES[LOG_CATEGORY_COUNT] = {
    "logStatusWarning", "logStatusDiscard", "logStatusError", "logDebug",
};

const char *const LOG_CATEGORY_DESCRIPTIONS[LOG_CATEGORY_COUNT] = {
    "calls that returned a warning (always logged)",
    "calls that returned a discard (always logged)",
    "calls that returned an error (always logged)",
    "call trace and model details (with loggingOn only)",
};

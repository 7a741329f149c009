/* The log categories an FMU declares in modelDescription.xml. */
#ifndef LOG_CATEGORIES_H
#define LOG_CATEGORIES_H

typedef enum {
    LOG_STATUS_WARNING = 1 << 0,
    LOG_STATUS_DISCARD = 1 << 1,
    LOG_STATUS_ERROR = 1 << 2,
    LOG_DEBUG = 1 << 3
} log_category;

enum { LOG_CATEGORY_COUNT = 4 };

/* indexed by the bit number of log_category */
extern const char *const LOG_CATEGORY_NAMES[LOG_CATEGORY_COUNT];
extern const char *const LOG_CATEGORY_DESCRIPTIONS[LOG_CATEGORY_COUNT];

#endif

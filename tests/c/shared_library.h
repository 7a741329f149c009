/* Loading an FMU's shared library the way importers do on each platform:
 * LoadLibrary / GetProcAddress on Windows, dlopen / dlsym elsewhere. This is
 * the only platform-specific part of the harnesses' importer (fmu_loader.c);
 * a build for another platform changes FMU_PLATFORM / FMU_LIBRARY_SUFFIX here. */
#ifndef SHARED_LIBRARY_H
#define SHARED_LIBRARY_H

#include <stdbool.h>
#include <stddef.h>

/* The FMI 2.0 binaries/<platform> folder and the library suffix of this build. */
#if defined(_WIN32)
#define FMU_PLATFORM "win64"
#define FMU_LIBRARY_SUFFIX ".dll"
#elif defined(__APPLE__)
#define FMU_PLATFORM "darwin64"
#define FMU_LIBRARY_SUFFIX ".dylib"
#else
#define FMU_PLATFORM "linux64"
#define FMU_LIBRARY_SUFFIX ".so"
#endif

/* The library at `path`, loaded with its symbols kept local; NULL on failure,
 * with the reason copied into error. */
void *library_open(const char *path, char *error, size_t error_size);
/* The address of the exported function `name`, or NULL. */
void *library_symbol(void *library, const char *name);
void library_close(void *library);

/* The file URI of folder (file:///C:/x/y on Windows, file:///x/y elsewhere), the
 * form importers pass as fmuResourceLocation; false when it does not fit. */
bool folder_uri(const char *folder, char *uri, size_t size);

#endif

/* Loading an FMU's shared library the way importers do on each platform:
 * LoadLibrary / GetProcAddress on Windows, dlopen / dlsym elsewhere. This is
 * the only platform-specific part of the harnesses' importer (fmu_loader.c). */
#ifndef SHARED_LIBRARY_H
#define SHARED_LIBRARY_H

#include <stdbool.h>
#include <stddef.h>

/* The binaries/<platform> folder and the library suffix of this build: FMI 2.0's
 * names, unless the build defines FMU_PLATFORM (e.g. -DFMU_PLATFORM='"aarch64-linux"',
 * FMI 3.0's name of a platform FMI 2.0 has none for). */
#if defined(_WIN32)
#define FMU_LIBRARY_SUFFIX ".dll"
#define FMU_DEFAULT_PLATFORM "win64"
#elif defined(__APPLE__)
#define FMU_LIBRARY_SUFFIX ".dylib"
#define FMU_DEFAULT_PLATFORM "darwin64"
#else
#define FMU_LIBRARY_SUFFIX ".so"
#define FMU_DEFAULT_PLATFORM "linux64"
#endif
#ifndef FMU_PLATFORM
#define FMU_PLATFORM FMU_DEFAULT_PLATFORM
#endif

/* FMI 3.0's platform tuple of this build: <architecture>-<operating system> */
#if defined(__x86_64__) || defined(_M_X64)
#define FMU3_ARCHITECTURE "x86_64"
#elif defined(__aarch64__) || defined(_M_ARM64)
#define FMU3_ARCHITECTURE "aarch64"
#else
#error "no FMI 3.0 platform tuple for this processor"
#endif
#if defined(_WIN32)
#define FMU3_PLATFORM FMU3_ARCHITECTURE "-windows"
#define PATH_SEPARATOR '\\'
#elif defined(__APPLE__)
#define FMU3_PLATFORM FMU3_ARCHITECTURE "-darwin"
#define PATH_SEPARATOR '/'
#else
#define FMU3_PLATFORM FMU3_ARCHITECTURE "-linux"
#define PATH_SEPARATOR '/'
#endif

/* The library at `path`, loaded with its symbols kept local; NULL on failure,
 * with the reason copied into error. */
void *library_open(const char *path, char *error, size_t error_size);
/* The address of the exported function `name`, or NULL. */
void *library_symbol(void *library, const char *name);
void library_close(void *library);

/* The absolute path of folder, in the platform's form (FMI 3.0's resourcePath); false
 * when it does not fit. */
bool absolute_path(const char *folder, char *path, size_t size);

/* The file URI of folder (file:///C:/x/y on Windows, file:///x/y elsewhere), the
 * form importers pass as fmuResourceLocation; false when it does not fit. */
bool folder_uri(const char *folder, char *uri, size_t size);

#endif

#if !defined(_WIN32)
#define _XOPEN_SOURCE 700 /* realpath */
#endif

#include "shared_library.h"

#include <stdio.h>
#include <string.h>

#if defined(_WIN32)

#include <windows.h>

void *library_open(const char *path, char *error, size_t error_size)
{
    HMODULE library = LoadLibraryA(path);
    if (!library) snprintf(error, error_size, "LoadLibrary(%s) failed: error %lu", path, GetLastError());
    return (void *)library;
}

void *library_symbol(void *library, const char *name)
{
    FARPROC function = GetProcAddress((HMODULE)library, name);
    void *address;
    memcpy(&address, &function, sizeof address); /* a function pointer, kept as a data pointer */
    return address;
}

void library_close(void *library)
{
    FreeLibrary((HMODULE)library);
}

bool absolute_path(const char *folder, char *path, size_t size)
{
    const DWORD n = GetFullPathNameA(folder, (DWORD)size, path, NULL);
    return n > 0 && n < size;
}

bool folder_uri(const char *folder, char *uri, size_t size)
{
    char absolute[MAX_PATH];
    if (!absolute_path(folder, absolute, sizeof absolute)) return false;
    for (char *c = absolute; *c; c++) {
        if (*c == '\\') *c = '/';
    }
    const int written = snprintf(uri, size, "file:///%s", absolute);
    return written > 0 && (size_t)written < size;
}

#else

#include <dlfcn.h>
#include <limits.h>
#include <stdlib.h>

void *library_open(const char *path, char *error, size_t error_size)
{
    void *library = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!library) snprintf(error, error_size, "%s", dlerror());
    return library;
}

void *library_symbol(void *library, const char *name)
{
    return dlsym(library, name);
}

void library_close(void *library)
{
    dlclose(library);
}

bool absolute_path(const char *folder, char *path, size_t size)
{
    char absolute[PATH_MAX];
    if (!realpath(folder, absolute) || strlen(absolute) >= size) return false;
    memcpy(path, absolute, strlen(absolute) + 1);
    return true;
}

bool folder_uri(const char *folder, char *uri, size_t size)
{
    char absolute[PATH_MAX];
    if (!absolute_path(folder, absolute, sizeof absolute)) return false;
    const int written = snprintf(uri, size, "file://%s", absolute);
    return written > 0 && (size_t)written < size;
}

#endif

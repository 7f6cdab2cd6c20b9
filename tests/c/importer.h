/*
 * What the two C importers share, cosim.c (FMI 2.0) and cosim3.c (FMI
 * 3.0): the check macro and its counters, the command line, loading the
 * library and resolving its functions by name. Each importer includes its
 * system and FMI headers first, then defines
 *   PROGRAM          its name, for messages ("cosim", "cosim3"),
 *   FMI_PREFIX       the prefix of the function names (fmi2, fmi3),
 *   ID_ARG           the name of the second argument in the usage line,
 *   VALUE_REFERENCE  the standard's value reference type,
 * and its struct F of function pointers (one member a function, named
 * without the prefix), then includes this header.
 */
#ifndef IMPORTER_H
#define IMPORTER_H

#ifdef _WIN32
#include <windows.h>
#else
#include <dlfcn.h>
#endif
#include <stdio.h>
#include <stdlib.h>

#define MAX_OUT 32

static int failures = 0;
static int errors_logged = 0;
static int environment_token = 42;

#define CHECK(cond, ...)                                                       \
    do {                                                                       \
        if (!(cond)) {                                                         \
            fprintf(stderr, PROGRAM ": line %d: check failed: %s: ", __LINE__, \
                    #cond);                                                    \
            fprintf(stderr, __VA_ARGS__);                                      \
            fprintf(stderr, "\n");                                             \
            failures++;                                                        \
        }                                                                      \
    } while (0)

/* The command line (see the usage line of each importer). */
struct run {
    int steps;
    double h;
    VALUE_REFERENCE in_vr, par_vr, out_vr[MAX_OUT];
    double in_value, par_value;
    size_t n_out;
};

/* Reads the command line into `r`; 0 (after the usage line) when it is
 * too short. */
static int parse_run(int argc, char **argv, struct run *r) {
    if (argc < 10) {
        fprintf(stderr, "usage: " PROGRAM " LIBRARY " ID_ARG
                        " STEPS H IN_VR IN_VALUE PAR_VR PAR_VALUE OUT_VR...\n");
        return 0;
    }
    r->steps = atoi(argv[3]);
    r->h = atof(argv[4]);
    r->in_vr = (VALUE_REFERENCE)strtoul(argv[5], NULL, 10);
    r->in_value = atof(argv[6]);
    r->par_vr = (VALUE_REFERENCE)strtoul(argv[7], NULL, 10);
    r->par_value = atof(argv[8]);
    r->n_out = 0;
    for (int i = 9; i < argc && r->n_out < MAX_OUT; i++)
        r->out_vr[r->n_out++] = (VALUE_REFERENCE)strtoul(argv[i], NULL, 10);
    return 1;
}

#ifdef _WIN32
static HMODULE library;
typedef FARPROC symbol;

static symbol resolve(const char *name) {
    symbol p = GetProcAddress(library, name);
    CHECK(p != NULL, "symbol %s missing", name);
    return p;
}

/* Loads the library at `path`; 0 (after a message) when it cannot. */
static int open_library(const char *path) {
    library = LoadLibraryA(path);
    if (!library) {
        fprintf(stderr, PROGRAM ": LoadLibrary(%s): error %lu\n", path,
                (unsigned long)GetLastError());
        return 0;
    }
    return 1;
}

static void close_library(void) { FreeLibrary(library); }
#else
static void *library;
typedef void *symbol;

static symbol resolve(const char *name) {
    symbol p = dlsym(library, name);
    CHECK(p != NULL, "symbol %s missing", name);
    return p;
}

/* Loads the library at `path`; 0 (after a message) when it cannot. */
static int open_library(const char *path) {
    library = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!library) {
        fprintf(stderr, PROGRAM ": dlopen: %s\n", dlerror());
        return 0;
    }
    return 1;
}

static void close_library(void) { dlclose(library); }
#endif

/* Casting the address dlsym (or GetProcAddress) returns to the function's
 * type is what POSIX (and Win32) prescribe; the union keeps -Wpedantic
 * quiet without changing that. */
#define RESOLVE_WITH(prefix, name)                                             \
    do {                                                                       \
        union {                                                                \
            symbol object;                                                     \
            prefix##name##TYPE *function;                                      \
        } u;                                                                   \
        u.object = resolve(#prefix #name);                                     \
        F.name = u.function;                                                   \
    } while (0)
#define RESOLVE_PREFIXED(prefix, name) RESOLVE_WITH(prefix, name)
#define RESOLVE(name) RESOLVE_PREFIXED(FMI_PREFIX, name)

#endif

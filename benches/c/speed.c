/*
 * The native C API's speed: loads an FMI 2.0 Co-Simulation library with
 * dlopen, instantiates it with logging off, optionally sets one Real
 * parameter, initializes, and times a loop of fmi2DoStep (CPU time of the
 * process, clock_gettime(CLOCK_PROCESS_CPUTIME_ID), and wall time).
 *
 * usage: speed LIBRARY GUID SECONDS H [VR VALUE]
 * Prints "cpu S wall S realtime F" (F = SECONDS / cpu time). Built and run
 * by benches/native_speed.py; the FMI 2.0 types it needs are declared here
 * by their standard meaning (void pointers, doubles, ints).
 */
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

typedef void *Component;
typedef struct {
    void (*logger)(void *, const char *, int, const char *, const char *, ...);
    void *(*allocate)(size_t, size_t);
    void (*free_memory)(void *);
    void *step_finished;
    void *environment;
} Callbacks;

static void quiet(void *env, const char *name, int status, const char *category,
                  const char *message, ...) {
    (void)env; (void)name; (void)status; (void)category; (void)message;
}

static double now(clockid_t clock) {
    struct timespec ts;
    clock_gettime(clock, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void *symbol(void *lib, const char *name) {
    void *f = dlsym(lib, name);
    if (!f) {
        fprintf(stderr, "speed: %s not found\n", name);
        exit(2);
    }
    return f;
}

int main(int argc, char **argv) {
    if (argc != 5 && argc != 7) {
        fprintf(stderr, "usage: speed LIBRARY GUID SECONDS H [VR VALUE]\n");
        return 2;
    }
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        fprintf(stderr, "speed: %s\n", dlerror());
        return 2;
    }
    Component (*instantiate)(const char *, int, const char *, const char *,
                             const Callbacks *, int, int) = symbol(lib, "fmi2Instantiate");
    int (*setup)(Component, int, double, double, int, double) =
        symbol(lib, "fmi2SetupExperiment");
    int (*enter)(Component) = symbol(lib, "fmi2EnterInitializationMode");
    int (*exit_init)(Component) = symbol(lib, "fmi2ExitInitializationMode");
    int (*set_real)(Component, const unsigned *, size_t, const double *) =
        symbol(lib, "fmi2SetReal");
    int (*do_step)(Component, double, double, int) = symbol(lib, "fmi2DoStep");
    void (*free_instance)(Component) = symbol(lib, "fmi2FreeInstance");

    Callbacks cb = {quiet, calloc, free, NULL, NULL};
    Component c = instantiate("speed", 1 /* fmi2CoSimulation */, argv[2], "", &cb, 0, 0);
    if (!c) {
        fprintf(stderr, "speed: fmi2Instantiate failed\n");
        return 1;
    }
    if (argc == 7) {
        unsigned vr = (unsigned)strtoul(argv[5], NULL, 10);
        double value = strtod(argv[6], NULL);
        if (set_real(c, &vr, 1, &value) != 0) {
            fprintf(stderr, "speed: fmi2SetReal failed\n");
            return 1;
        }
    }
    double seconds = strtod(argv[3], NULL), h = strtod(argv[4], NULL);
    long steps = (long)(seconds / h + 0.5);
    if (setup(c, 0, 0.0, 0.0, 0, 0.0) != 0 || enter(c) != 0 || exit_init(c) != 0) {
        fprintf(stderr, "speed: initialization failed\n");
        return 1;
    }
    double cpu0 = now(CLOCK_PROCESS_CPUTIME_ID), wall0 = now(CLOCK_MONOTONIC);
    for (long k = 0; k < steps; k++) {
        if (do_step(c, (double)k * h, h, 1) != 0) {
            fprintf(stderr, "speed: fmi2DoStep failed at step %ld\n", k);
            return 1;
        }
    }
    double cpu = now(CLOCK_PROCESS_CPUTIME_ID) - cpu0, wall = now(CLOCK_MONOTONIC) - wall0;
    printf("cpu %.6f wall %.6f realtime %.1f\n", cpu, wall, seconds / cpu);
    free_instance(c);
    dlclose(lib);
    return 0;
}

/*
 * A minimal FMI 2.0 Co-Simulation importer in C: loads fish.so with dlopen,
 * resolves all 34 functions, and runs a co-simulation loop with FMU state
 * save/restore, serialization, reset and a few error paths, checking every
 * status. Built with -Wall -Wextra -Werror against the standard's headers
 * and the generated include/fish.h (whose prototypes must agree with the
 * standard's, or the compiler rejects the redeclaration), and run under
 * valgrind by tests/ffi_c.rs.
 *
 * The same program runs every platform's library: built with gcc for
 * linux64 (dlopen), with MinGW for win64 (LoadLibrary, run under wine) and
 * with aarch64-linux-gnu-gcc for aarch64-linux (run under qemu-user), by
 * tests/platforms.rs, which compares the outputs the runs print.
 *
 * usage: cosim LIBRARY GUID STEPS H IN_VR IN_VALUE PAR_VR PAR_VALUE OUT_VR...
 *   IN_VR is a Real input set before initialization and changed mid-run,
 *   PAR_VR a Real parameter set before initialization, OUT_VR the Real
 *   outputs read after every step (at most 32). With COSIM_PRINT=1 in the
 *   environment, the first run's outputs are printed after every step as
 *   "out K V1 V2 ..." with 17 significant digits.
 * Exit status 0 when every check passes.
 */
#ifdef _WIN32
/* C99 printf formats (%zu) in MinGW's C runtime. */
#define __USE_MINGW_ANSI_STDIO 1
#include <windows.h>
#else
#include <dlfcn.h>
#endif
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "fish.h"

#define PROGRAM "cosim"
#define FMI_PREFIX fmi2
#define ID_ARG "GUID"
#define VALUE_REFERENCE fmi2ValueReference
#include "importer.h"

static void logger(fmi2ComponentEnvironment env, fmi2String instance,
                   fmi2Status status, fmi2String category, fmi2String format,
                   ...) {
    char text[4096];
    va_list args;
    va_start(args, format);
    vsnprintf(text, sizeof text, format, args);
    va_end(args);
    CHECK(env == &environment_token, "componentEnvironment changed");
    CHECK(category != NULL, "NULL category");
    CHECK(instance != NULL, "NULL instance name");
    CHECK(strcmp(format, "%s") == 0, "format is \"%s\"", format);
    if (status >= fmi2Error)
        errors_logged++;
    printf("[%s] %s (status %d): %s\n", category ? category : "NULL",
           instance ? instance : "NULL", (int)status, text);
}

/* The functions, resolved by name with the standard's typedefs. */
static struct {
    fmi2GetTypesPlatformTYPE *GetTypesPlatform;
    fmi2GetVersionTYPE *GetVersion;
    fmi2SetDebugLoggingTYPE *SetDebugLogging;
    fmi2InstantiateTYPE *Instantiate;
    fmi2FreeInstanceTYPE *FreeInstance;
    fmi2SetupExperimentTYPE *SetupExperiment;
    fmi2EnterInitializationModeTYPE *EnterInitializationMode;
    fmi2ExitInitializationModeTYPE *ExitInitializationMode;
    fmi2TerminateTYPE *Terminate;
    fmi2ResetTYPE *Reset;
    fmi2GetRealTYPE *GetReal;
    fmi2GetIntegerTYPE *GetInteger;
    fmi2GetBooleanTYPE *GetBoolean;
    fmi2GetStringTYPE *GetString;
    fmi2SetRealTYPE *SetReal;
    fmi2SetIntegerTYPE *SetInteger;
    fmi2SetBooleanTYPE *SetBoolean;
    fmi2SetStringTYPE *SetString;
    fmi2GetFMUstateTYPE *GetFMUstate;
    fmi2SetFMUstateTYPE *SetFMUstate;
    fmi2FreeFMUstateTYPE *FreeFMUstate;
    fmi2SerializedFMUstateSizeTYPE *SerializedFMUstateSize;
    fmi2SerializeFMUstateTYPE *SerializeFMUstate;
    fmi2DeSerializeFMUstateTYPE *DeSerializeFMUstate;
    fmi2GetDirectionalDerivativeTYPE *GetDirectionalDerivative;
    fmi2SetRealInputDerivativesTYPE *SetRealInputDerivatives;
    fmi2GetRealOutputDerivativesTYPE *GetRealOutputDerivatives;
    fmi2DoStepTYPE *DoStep;
    fmi2CancelStepTYPE *CancelStep;
    fmi2GetStatusTYPE *GetStatus;
    fmi2GetRealStatusTYPE *GetRealStatus;
    fmi2GetIntegerStatusTYPE *GetIntegerStatus;
    fmi2GetBooleanStatusTYPE *GetBooleanStatus;
    fmi2GetStringStatusTYPE *GetStringStatus;
} F;

static void resolve_all(void) {
    RESOLVE(GetTypesPlatform);
    RESOLVE(GetVersion);
    RESOLVE(SetDebugLogging);
    RESOLVE(Instantiate);
    RESOLVE(FreeInstance);
    RESOLVE(SetupExperiment);
    RESOLVE(EnterInitializationMode);
    RESOLVE(ExitInitializationMode);
    RESOLVE(Terminate);
    RESOLVE(Reset);
    RESOLVE(GetReal);
    RESOLVE(GetInteger);
    RESOLVE(GetBoolean);
    RESOLVE(GetString);
    RESOLVE(SetReal);
    RESOLVE(SetInteger);
    RESOLVE(SetBoolean);
    RESOLVE(SetString);
    RESOLVE(GetFMUstate);
    RESOLVE(SetFMUstate);
    RESOLVE(FreeFMUstate);
    RESOLVE(SerializedFMUstateSize);
    RESOLVE(SerializeFMUstate);
    RESOLVE(DeSerializeFMUstate);
    RESOLVE(GetDirectionalDerivative);
    RESOLVE(SetRealInputDerivatives);
    RESOLVE(GetRealOutputDerivatives);
    RESOLVE(DoStep);
    RESOLVE(CancelStep);
    RESOLVE(GetStatus);
    RESOLVE(GetRealStatus);
    RESOLVE(GetIntegerStatus);
    RESOLVE(GetBooleanStatus);
    RESOLVE(GetStringStatus);
}

static const fmi2CallbackFunctions callbacks = {
    logger, NULL, NULL, NULL, &environment_token};

static fmi2Component instantiate(const char *name, const char *guid) {
    /* The name is copied by the FMU: pass a buffer that is freed at once. */
    char *copy = malloc(strlen(name) + 1);
    if (!copy)
        return NULL;
    strcpy(copy, name);
    fmi2Component c = F.Instantiate(copy, fmi2CoSimulation, guid,
                                    "file:///nonexistent/resources",
                                    &callbacks, fmi2False, fmi2False);
    free(copy);
    return c;
}

static void initialize(fmi2Component c, const struct run *r) {
    CHECK(F.SetReal(c, &r->par_vr, 1, &r->par_value) == fmi2OK, "set parameter");
    CHECK(F.SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) == fmi2OK,
          "setup");
    CHECK(F.EnterInitializationMode(c) == fmi2OK, "enter init");
    CHECK(F.SetReal(c, &r->in_vr, 1, &r->in_value) == fmi2OK, "set input");
    CHECK(F.ExitInitializationMode(c) == fmi2OK, "exit init");
}

/* Steps from step `from` to `to`, storing the outputs after each step. */
static void simulate(fmi2Component c, const struct run *r, int from, int to,
                     double *out) {
    for (int k = from; k < to; k++) {
        if (k == r->steps / 2) {
            double changed = r->in_value * 0.5;
            CHECK(F.SetReal(c, &r->in_vr, 1, &changed) == fmi2OK, "input");
        }
        CHECK(F.DoStep(c, k * r->h, r->h, fmi2True) == fmi2OK, "step %d", k);
        double *o = out + (size_t)k * r->n_out;
        CHECK(F.GetReal(c, r->out_vr, r->n_out, o) == fmi2OK, "get %d", k);
        for (size_t i = 0; i < r->n_out; i++)
            CHECK(isfinite(o[i]), "output %zu finite at step %d", i, k);
    }
}

int main(int argc, char **argv) {
    struct run r;
    if (!parse_run(argc, argv, &r))
        return 2;
    const char *guid = argv[2];

    if (!open_library(argv[1]))
        return 2;
    resolve_all();
    if (failures)
        return 1;

    CHECK(strcmp(F.GetTypesPlatform(), "default") == 0, "types platform");
    CHECK(strcmp(F.GetVersion(), "2.0") == 0, "version");

    /* A wrong GUID and a wrong fmuType are refused with a message (an
       fmuType that is neither interface: fish.fmu offers both, the
       controller Co-Simulation only, and this importer runs either). */
    int before = errors_logged;
    CHECK(F.Instantiate("bad", fmi2CoSimulation, "{wrong}", NULL, &callbacks,
                        fmi2False, fmi2False) == NULL,
          "wrong GUID accepted");
    CHECK(F.Instantiate("bad", (fmi2Type)42, guid, NULL, &callbacks,
                        fmi2False, fmi2False) == NULL,
          "an unknown fmuType accepted");
    CHECK(errors_logged == before + 2, "both refusals logged");
    CHECK(F.Instantiate("bad", fmi2CoSimulation, guid, NULL, NULL, fmi2False,
                        fmi2False) == NULL,
          "NULL functions accepted");

    size_t n = (size_t)r.steps * r.n_out;
    double *first = calloc(n, sizeof *first);
    double *second = calloc(n, sizeof *second);
    if (!first || !second)
        return 2;

    fmi2Component c = instantiate("fish", guid);
    CHECK(c != NULL, "instantiate");
    if (!c)
        return 1;
    const char *cats[] = {"logStatusError"};
    CHECK(F.SetDebugLogging(c, fmi2True, 1, cats) == fmi2OK, "debug logging");
    initialize(c, &r);

    /* Zero-length calls with NULL arrays are fine. */
    CHECK(F.GetReal(c, NULL, 0, NULL) == fmi2OK, "empty get");
    CHECK(F.SetReal(c, NULL, 0, NULL) == fmi2OK, "empty set");

    /* Run to the middle, save the state (in memory and serialized). */
    int mid = r.steps / 2;
    simulate(c, &r, 0, mid, first);
    fmi2FMUstate saved = NULL;
    CHECK(F.GetFMUstate(c, &saved) == fmi2OK && saved, "get state");
    size_t size = 0;
    CHECK(F.SerializedFMUstateSize(c, saved, &size) == fmi2OK && size > 0,
          "state size");
    fmi2Byte *bytes = malloc(size);
    if (!bytes)
        return 2;
    CHECK(F.SerializeFMUstate(c, saved, bytes, size) == fmi2OK, "serialize");
    simulate(c, &r, mid, r.steps, first);
    const char *print = getenv("COSIM_PRINT");
    if (print && strcmp(print, "1") == 0) {
        for (int k = 0; k < r.steps; k++) {
            printf("out %d", k);
            for (size_t i = 0; i < r.n_out; i++)
                printf(" %.17g", first[(size_t)k * r.n_out + i]);
            printf("\n");
        }
    }

    double t_end = 0.0;
    CHECK(F.GetRealStatus(c, fmi2LastSuccessfulTime, &t_end) == fmi2OK,
          "last successful time");
    CHECK(fabs(t_end - r.steps * r.h) < 1e-9, "t_end %g", t_end);
    fmi2Boolean terminated = fmi2True;
    CHECK(F.GetBooleanStatus(c, fmi2Terminated, &terminated) == fmi2OK &&
              terminated == fmi2False,
          "terminated status");

    /* Back to the middle: the second half again, bit for bit. */
    CHECK(F.SetFMUstate(c, saved) == fmi2OK, "set state");
    memcpy(second, first, (size_t)mid * r.n_out * sizeof *first);
    simulate(c, &r, mid, r.steps, second);
    CHECK(memcmp(first, second, n * sizeof *first) == 0,
          "restored state continues bit-identically");

    /* The serialized state in a second instance: the same again. */
    fmi2Component d = instantiate("fish2", guid);
    CHECK(d != NULL, "second instance");
    fmi2FMUstate loaded = NULL;
    CHECK(F.DeSerializeFMUstate(d, bytes, size, &loaded) == fmi2OK && loaded,
          "deserialize");
    CHECK(F.SetFMUstate(d, loaded) == fmi2OK, "set deserialized state");
    memset(second, 0, n * sizeof *second);
    memcpy(second, first, (size_t)mid * r.n_out * sizeof *first);
    simulate(d, &r, mid, r.steps, second);
    CHECK(memcmp(first, second, n * sizeof *first) == 0,
          "deserialized state continues bit-identically");

    /* A NaN input is refused, and the refusal reaches the logger. */
    before = errors_logged;
    double not_a_number = NAN;
    CHECK(F.SetReal(d, &r.in_vr, 1, &not_a_number) == fmi2Error,
          "NaN input accepted");
    CHECK(errors_logged == before + 1, "NaN refusal not logged");
    CHECK(F.Reset(d) == fmi2OK, "reset after the NaN refusal");

    /* A corrupted buffer is refused. */
    bytes[size / 2] ^= 0x10;
    fmi2FMUstate bad = NULL;
    CHECK(F.DeSerializeFMUstate(d, bytes, size, &bad) == fmi2Error && !bad,
          "corrupt state refused");
    CHECK(F.FreeFMUstate(d, &loaded) == fmi2OK && loaded == NULL, "free state");
    CHECK(F.Reset(d) == fmi2OK, "reset after error");
    F.FreeInstance(d);

    /* Unsupported functions say no. */
    CHECK(F.CancelStep(c) == fmi2Error, "cancel");
    CHECK(F.Reset(c) == fmi2OK, "reset");

    /* Reset: a fresh run, bit for bit. */
    initialize(c, &r);
    memset(second, 0, n * sizeof *second);
    simulate(c, &r, 0, r.steps, second);
    CHECK(memcmp(first, second, n * sizeof *first) == 0,
          "reset reproduces the run");
    CHECK(F.Terminate(c) == fmi2OK, "terminate");
    CHECK(F.FreeFMUstate(c, &saved) == fmi2OK, "free state");
    F.FreeInstance(c);

    free(bytes);
    free(first);
    free(second);
    close_library();
    printf("cosim: %d steps of %g s, %zu outputs, %d failures\n", r.steps, r.h,
           r.n_out, failures);
    return failures ? 1 : 0;
}

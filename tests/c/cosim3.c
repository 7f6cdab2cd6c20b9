/*
 * A minimal FMI 3.0 importer in C: loads an FMI 3.0 library (fish_fmi3.so
 * or controller_fmi3.so) with dlopen (LoadLibrary on Windows), resolves
 * all 75 functions of fmi3Functions.h by name with the standard's
 * typedefs, and runs a co-simulation loop with FMU state save/restore,
 * serialization, reset and a few error paths, checking every status; with
 * COSIM_ME=1 also a short Model Exchange sequence. Built with -Wall
 * -Wextra -Werror -Wpedantic against the standard's FMI 3.0 headers
 * (fmi-sys ships them) and run under valgrind by tests/ffi_c_fmi3.rs.
 *
 * usage: cosim3 LIBRARY TOKEN STEPS H IN_VR IN_VALUE PAR_VR PAR_VALUE OUT_VR...
 *   as tests/c/cosim.c (the FMI 2.0 importer): IN_VR is a Float64 input
 *   set before initialization and halved mid-run, PAR_VR a Float64
 *   parameter set before initialization, OUT_VR the Float64 outputs read
 *   after every step (at most 32). With COSIM_PRINT=1 the first run's
 *   outputs are printed after every step as "out K V1 V2 ..." with 17
 *   significant digits. Exit status 0 when every check passes.
 */
#ifdef _WIN32
#define __USE_MINGW_ANSI_STDIO 1
#include <windows.h>
#else
#include <dlfcn.h>
#endif
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi3Functions.h"

#define PROGRAM "cosim3"
#define FMI_PREFIX fmi3
#define ID_ARG "TOKEN"
#define VALUE_REFERENCE fmi3ValueReference
#include "importer.h"

static void log_message(fmi3InstanceEnvironment env, fmi3Status status,
                        fmi3String category, fmi3String message) {
    CHECK(env == &environment_token, "instanceEnvironment changed");
    CHECK(category != NULL, "NULL category");
    CHECK(message != NULL, "NULL message");
    if (status >= fmi3Error)
        errors_logged++;
    printf("[%s] (status %d): %s\n", category ? category : "NULL", (int)status,
           message ? message : "NULL");
}

/* Every function, resolved by name with the standard's typedefs. */
static struct {
    fmi3GetVersionTYPE *GetVersion;
    fmi3SetDebugLoggingTYPE *SetDebugLogging;
    fmi3InstantiateModelExchangeTYPE *InstantiateModelExchange;
    fmi3InstantiateCoSimulationTYPE *InstantiateCoSimulation;
    fmi3InstantiateScheduledExecutionTYPE *InstantiateScheduledExecution;
    fmi3FreeInstanceTYPE *FreeInstance;
    fmi3EnterInitializationModeTYPE *EnterInitializationMode;
    fmi3ExitInitializationModeTYPE *ExitInitializationMode;
    fmi3EnterEventModeTYPE *EnterEventMode;
    fmi3TerminateTYPE *Terminate;
    fmi3ResetTYPE *Reset;
    fmi3GetFloat32TYPE *GetFloat32;
    fmi3GetFloat64TYPE *GetFloat64;
    fmi3GetInt8TYPE *GetInt8;
    fmi3GetUInt8TYPE *GetUInt8;
    fmi3GetInt16TYPE *GetInt16;
    fmi3GetUInt16TYPE *GetUInt16;
    fmi3GetInt32TYPE *GetInt32;
    fmi3GetUInt32TYPE *GetUInt32;
    fmi3GetInt64TYPE *GetInt64;
    fmi3GetUInt64TYPE *GetUInt64;
    fmi3GetBooleanTYPE *GetBoolean;
    fmi3GetStringTYPE *GetString;
    fmi3GetBinaryTYPE *GetBinary;
    fmi3GetClockTYPE *GetClock;
    fmi3SetFloat32TYPE *SetFloat32;
    fmi3SetFloat64TYPE *SetFloat64;
    fmi3SetInt8TYPE *SetInt8;
    fmi3SetUInt8TYPE *SetUInt8;
    fmi3SetInt16TYPE *SetInt16;
    fmi3SetUInt16TYPE *SetUInt16;
    fmi3SetInt32TYPE *SetInt32;
    fmi3SetUInt32TYPE *SetUInt32;
    fmi3SetInt64TYPE *SetInt64;
    fmi3SetUInt64TYPE *SetUInt64;
    fmi3SetBooleanTYPE *SetBoolean;
    fmi3SetStringTYPE *SetString;
    fmi3SetBinaryTYPE *SetBinary;
    fmi3SetClockTYPE *SetClock;
    fmi3GetNumberOfVariableDependenciesTYPE *GetNumberOfVariableDependencies;
    fmi3GetVariableDependenciesTYPE *GetVariableDependencies;
    fmi3GetFMUStateTYPE *GetFMUState;
    fmi3SetFMUStateTYPE *SetFMUState;
    fmi3FreeFMUStateTYPE *FreeFMUState;
    fmi3SerializedFMUStateSizeTYPE *SerializedFMUStateSize;
    fmi3SerializeFMUStateTYPE *SerializeFMUState;
    fmi3DeserializeFMUStateTYPE *DeserializeFMUState;
    fmi3GetDirectionalDerivativeTYPE *GetDirectionalDerivative;
    fmi3GetAdjointDerivativeTYPE *GetAdjointDerivative;
    fmi3EnterConfigurationModeTYPE *EnterConfigurationMode;
    fmi3ExitConfigurationModeTYPE *ExitConfigurationMode;
    fmi3GetIntervalDecimalTYPE *GetIntervalDecimal;
    fmi3GetIntervalFractionTYPE *GetIntervalFraction;
    fmi3GetShiftDecimalTYPE *GetShiftDecimal;
    fmi3GetShiftFractionTYPE *GetShiftFraction;
    fmi3SetIntervalDecimalTYPE *SetIntervalDecimal;
    fmi3SetIntervalFractionTYPE *SetIntervalFraction;
    fmi3SetShiftDecimalTYPE *SetShiftDecimal;
    fmi3SetShiftFractionTYPE *SetShiftFraction;
    fmi3EvaluateDiscreteStatesTYPE *EvaluateDiscreteStates;
    fmi3UpdateDiscreteStatesTYPE *UpdateDiscreteStates;
    fmi3EnterContinuousTimeModeTYPE *EnterContinuousTimeMode;
    fmi3CompletedIntegratorStepTYPE *CompletedIntegratorStep;
    fmi3SetTimeTYPE *SetTime;
    fmi3SetContinuousStatesTYPE *SetContinuousStates;
    fmi3GetContinuousStateDerivativesTYPE *GetContinuousStateDerivatives;
    fmi3GetEventIndicatorsTYPE *GetEventIndicators;
    fmi3GetContinuousStatesTYPE *GetContinuousStates;
    fmi3GetNominalsOfContinuousStatesTYPE *GetNominalsOfContinuousStates;
    fmi3GetNumberOfEventIndicatorsTYPE *GetNumberOfEventIndicators;
    fmi3GetNumberOfContinuousStatesTYPE *GetNumberOfContinuousStates;
    fmi3EnterStepModeTYPE *EnterStepMode;
    fmi3GetOutputDerivativesTYPE *GetOutputDerivatives;
    fmi3DoStepTYPE *DoStep;
    fmi3ActivateModelPartitionTYPE *ActivateModelPartition;
} F;

static void resolve_all(void) {
    RESOLVE(GetVersion);
    RESOLVE(SetDebugLogging);
    RESOLVE(InstantiateModelExchange);
    RESOLVE(InstantiateCoSimulation);
    RESOLVE(InstantiateScheduledExecution);
    RESOLVE(FreeInstance);
    RESOLVE(EnterInitializationMode);
    RESOLVE(ExitInitializationMode);
    RESOLVE(EnterEventMode);
    RESOLVE(Terminate);
    RESOLVE(Reset);
    RESOLVE(GetFloat32);
    RESOLVE(GetFloat64);
    RESOLVE(GetInt8);
    RESOLVE(GetUInt8);
    RESOLVE(GetInt16);
    RESOLVE(GetUInt16);
    RESOLVE(GetInt32);
    RESOLVE(GetUInt32);
    RESOLVE(GetInt64);
    RESOLVE(GetUInt64);
    RESOLVE(GetBoolean);
    RESOLVE(GetString);
    RESOLVE(GetBinary);
    RESOLVE(GetClock);
    RESOLVE(SetFloat32);
    RESOLVE(SetFloat64);
    RESOLVE(SetInt8);
    RESOLVE(SetUInt8);
    RESOLVE(SetInt16);
    RESOLVE(SetUInt16);
    RESOLVE(SetInt32);
    RESOLVE(SetUInt32);
    RESOLVE(SetInt64);
    RESOLVE(SetUInt64);
    RESOLVE(SetBoolean);
    RESOLVE(SetString);
    RESOLVE(SetBinary);
    RESOLVE(SetClock);
    RESOLVE(GetNumberOfVariableDependencies);
    RESOLVE(GetVariableDependencies);
    RESOLVE(GetFMUState);
    RESOLVE(SetFMUState);
    RESOLVE(FreeFMUState);
    RESOLVE(SerializedFMUStateSize);
    RESOLVE(SerializeFMUState);
    RESOLVE(DeserializeFMUState);
    RESOLVE(GetDirectionalDerivative);
    RESOLVE(GetAdjointDerivative);
    RESOLVE(EnterConfigurationMode);
    RESOLVE(ExitConfigurationMode);
    RESOLVE(GetIntervalDecimal);
    RESOLVE(GetIntervalFraction);
    RESOLVE(GetShiftDecimal);
    RESOLVE(GetShiftFraction);
    RESOLVE(SetIntervalDecimal);
    RESOLVE(SetIntervalFraction);
    RESOLVE(SetShiftDecimal);
    RESOLVE(SetShiftFraction);
    RESOLVE(EvaluateDiscreteStates);
    RESOLVE(UpdateDiscreteStates);
    RESOLVE(EnterContinuousTimeMode);
    RESOLVE(CompletedIntegratorStep);
    RESOLVE(SetTime);
    RESOLVE(SetContinuousStates);
    RESOLVE(GetContinuousStateDerivatives);
    RESOLVE(GetEventIndicators);
    RESOLVE(GetContinuousStates);
    RESOLVE(GetNominalsOfContinuousStates);
    RESOLVE(GetNumberOfEventIndicators);
    RESOLVE(GetNumberOfContinuousStates);
    RESOLVE(EnterStepMode);
    RESOLVE(GetOutputDerivatives);
    RESOLVE(DoStep);
    RESOLVE(ActivateModelPartition);
}

static fmi3Instance instantiate(const char *name, const char *token) {
    /* The name is copied by the FMU: pass a buffer that is freed at once. */
    char *copy = malloc(strlen(name) + 1);
    if (!copy)
        return NULL;
    strcpy(copy, name);
    fmi3Instance c = F.InstantiateCoSimulation(
        copy, token, "/nonexistent/resources/", fmi3False, fmi3False,
        fmi3False, fmi3False, NULL, 0, &environment_token, log_message, NULL);
    free(copy);
    return c;
}

static void initialize(fmi3Instance c, const struct run *r) {
    CHECK(F.SetFloat64(c, &r->par_vr, 1, &r->par_value, 1) == fmi3OK,
          "set parameter");
    CHECK(F.EnterInitializationMode(c, fmi3False, 0.0, 0.0, fmi3False, 0.0) ==
              fmi3OK,
          "enter init");
    CHECK(F.SetFloat64(c, &r->in_vr, 1, &r->in_value, 1) == fmi3OK,
          "set input");
    CHECK(F.ExitInitializationMode(c) == fmi3OK, "exit init");
}

/* Steps from step `from` to `to`, storing the outputs after each step. */
static void simulate(fmi3Instance c, const struct run *r, int from, int to,
                     double *out) {
    for (int k = from; k < to; k++) {
        if (k == r->steps / 2) {
            double changed = r->in_value * 0.5;
            CHECK(F.SetFloat64(c, &r->in_vr, 1, &changed, 1) == fmi3OK,
                  "input");
        }
        fmi3Boolean event = fmi3True, terminate = fmi3True, early = fmi3True;
        fmi3Float64 last = -1.0;
        CHECK(F.DoStep(c, k * r->h, r->h, fmi3True, &event, &terminate, &early,
                       &last) == fmi3OK,
              "step %d", k);
        CHECK(!event && !terminate && !early, "step %d flags", k);
        CHECK(last == k * r->h + r->h, "step %d lastSuccessfulTime %g", k,
              last);
        double *o = out + (size_t)k * r->n_out;
        CHECK(F.GetFloat64(c, r->out_vr, r->n_out, o, r->n_out) == fmi3OK,
              "get %d", k);
        for (size_t i = 0; i < r->n_out; i++)
            CHECK(isfinite(o[i]), "output %zu finite at step %d", i, k);
    }
}

/* A few Model Exchange calls: the counts, the event iteration, the
 * derivatives at the initial state, and a wrong-mode call refused. */
static void model_exchange(const char *token) {
    fmi3Instance m =
        F.InstantiateModelExchange("fish-me", token, NULL, fmi3False,
                                   fmi3False, &environment_token, log_message);
    CHECK(m != NULL, "instantiate Model Exchange");
    if (!m)
        return;
    size_t nx = 0, nz = 99;
    CHECK(F.GetNumberOfContinuousStates(m, &nx) == fmi3OK && nx > 0, "nx");
    CHECK(F.GetNumberOfEventIndicators(m, &nz) == fmi3OK && nz == 0, "nz");
    CHECK(F.EnterInitializationMode(m, fmi3False, 0.0, 0.0, fmi3False, 0.0) ==
              fmi3OK,
          "ME enter init");
    CHECK(F.ExitInitializationMode(m) == fmi3OK, "ME exit init");
    fmi3Boolean need = fmi3True, term = fmi3True, nom = fmi3True,
                val = fmi3True, defined = fmi3True;
    fmi3Float64 next = -1.0;
    CHECK(F.UpdateDiscreteStates(m, &need, &term, &nom, &val, &defined,
                                 &next) == fmi3OK &&
              !need && !term && !defined,
          "update discrete states");
    CHECK(F.EnterContinuousTimeMode(m) == fmi3OK, "continuous-time mode");
    double *x = calloc(nx, sizeof *x);
    double *dx = calloc(nx, sizeof *dx);
    double *nominal = calloc(nx, sizeof *nominal);
    if (!x || !dx || !nominal)
        exit(2);
    CHECK(F.GetContinuousStates(m, x, nx) == fmi3OK, "states");
    CHECK(F.GetNominalsOfContinuousStates(m, nominal, nx) == fmi3OK, "nominals");
    CHECK(F.SetTime(m, 0.001) == fmi3OK, "set time");
    CHECK(F.SetContinuousStates(m, x, nx) == fmi3OK, "set states");
    CHECK(F.GetContinuousStateDerivatives(m, dx, nx) == fmi3OK, "derivatives");
    for (size_t i = 0; i < nx; i++)
        CHECK(isfinite(dx[i]) && nominal[i] > 0.0, "state %zu", i);
    CHECK(F.GetContinuousStateDerivatives(m, dx, nx + 1) == fmi3Error,
          "a wrong nx accepted");
    fmi3Boolean enter = fmi3True;
    CHECK(F.Reset(m) == fmi3OK, "ME reset");
    CHECK(F.CompletedIntegratorStep(m, fmi3True, &enter, &term) == fmi3Error,
          "a step outside Continuous-Time Mode accepted");
    F.FreeInstance(m);
    free(x);
    free(dx);
    free(nominal);
}

int main(int argc, char **argv) {
    struct run r;
    if (!parse_run(argc, argv, &r))
        return 2;
    const char *token = argv[2];

    if (!open_library(argv[1]))
        return 2;
    resolve_all();
    if (failures)
        return 1;

    CHECK(strcmp(F.GetVersion(), "3.0") == 0, "version");

    /* A wrong token, event mode and Scheduled Execution are refused with a
       message; no logger is allowed (and then nothing is logged). */
    int before = errors_logged;
    CHECK(F.InstantiateCoSimulation("bad", "{wrong}", NULL, fmi3False,
                                    fmi3False, fmi3False, fmi3False, NULL, 0,
                                    &environment_token, log_message,
                                    NULL) == NULL,
          "wrong token accepted");
    CHECK(F.InstantiateCoSimulation("bad", token, NULL, fmi3False, fmi3False,
                                    fmi3True, fmi3False, NULL, 0,
                                    &environment_token, log_message,
                                    NULL) == NULL,
          "eventModeUsed accepted");
    CHECK(F.InstantiateScheduledExecution("bad", token, NULL, fmi3False,
                                          fmi3False, &environment_token,
                                          log_message, NULL, NULL,
                                          NULL) == NULL,
          "Scheduled Execution accepted");
    CHECK(errors_logged == before + 3, "the three refusals logged");
    fmi3Instance quiet =
        F.InstantiateCoSimulation("quiet", token, NULL, fmi3False, fmi3False,
                                  fmi3False, fmi3False, NULL, 0, NULL, NULL,
                                  NULL);
    CHECK(quiet != NULL, "no logger");
    CHECK(F.ExitInitializationMode(quiet) == fmi3Error, "illegal call");
    F.FreeInstance(quiet);

    size_t n = (size_t)r.steps * r.n_out;
    double *first = calloc(n, sizeof *first);
    double *second = calloc(n, sizeof *second);
    if (!first || !second)
        return 2;

    fmi3Instance c = instantiate("fish", token);
    CHECK(c != NULL, "instantiate");
    if (!c)
        return 1;
    const char *cats[] = {"logStatusError"};
    CHECK(F.SetDebugLogging(c, fmi3True, 1, cats) == fmi3OK, "debug logging");

    /* A call in the wrong state is an error, logged; reset recovers. */
    before = errors_logged;
    fmi3Boolean e, t, ea;
    fmi3Float64 l;
    CHECK(F.DoStep(c, 0.0, r.h, fmi3True, &e, &t, &ea, &l) == fmi3Error,
          "doStep before initialization");
    CHECK(errors_logged == before + 1, "the illegal call logged");
    CHECK(F.Reset(c) == fmi3OK, "reset");
    initialize(c, &r);

    /* Zero-length calls with NULL arrays are fine; nValues must match. */
    CHECK(F.GetFloat64(c, NULL, 0, NULL, 0) == fmi3OK, "empty get");
    CHECK(F.SetFloat64(c, NULL, 0, NULL, 0) == fmi3OK, "empty set");
    CHECK(F.GetInt16(c, NULL, 0, NULL, 0) == fmi3OK, "empty get of a type");
    double two[2];
    CHECK(F.GetFloat64(c, r.out_vr, 1, two, 2) == fmi3Error, "nValues 2 of 1");
    CHECK(F.Reset(c) == fmi3OK, "reset");
    initialize(c, &r);

    /* Run to the middle, save the state (in memory and serialized). */
    int mid = r.steps / 2;
    simulate(c, &r, 0, mid, first);
    fmi3FMUState saved = NULL;
    CHECK(F.GetFMUState(c, &saved) == fmi3OK && saved, "get state");
    size_t size = 0;
    CHECK(F.SerializedFMUStateSize(c, saved, &size) == fmi3OK && size > 0,
          "state size");
    fmi3Byte *bytes = malloc(size);
    if (!bytes)
        return 2;
    CHECK(F.SerializeFMUState(c, saved, bytes, size) == fmi3OK, "serialize");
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

    /* Back to the middle: the second half again, bit for bit. */
    CHECK(F.SetFMUState(c, saved) == fmi3OK, "set state");
    memcpy(second, first, (size_t)mid * r.n_out * sizeof *first);
    simulate(c, &r, mid, r.steps, second);
    CHECK(memcmp(first, second, n * sizeof *first) == 0,
          "restored state continues bit-identically");

    /* The serialized state in a second instance: the same again. */
    fmi3Instance d = instantiate("fish2", token);
    CHECK(d != NULL, "second instance");
    fmi3FMUState loaded = NULL;
    CHECK(F.DeserializeFMUState(d, bytes, size, &loaded) == fmi3OK && loaded,
          "deserialize");
    CHECK(F.SetFMUState(d, loaded) == fmi3OK, "set deserialized state");
    memset(second, 0, n * sizeof *second);
    memcpy(second, first, (size_t)mid * r.n_out * sizeof *first);
    simulate(d, &r, mid, r.steps, second);
    CHECK(memcmp(first, second, n * sizeof *first) == 0,
          "deserialized state continues bit-identically");

    /* A NaN input is refused, and the refusal reaches the logger. */
    before = errors_logged;
    double not_a_number = NAN;
    CHECK(F.SetFloat64(d, &r.in_vr, 1, &not_a_number, 1) == fmi3Error,
          "NaN input accepted");
    CHECK(errors_logged == before + 1, "NaN refusal not logged");
    CHECK(F.Reset(d) == fmi3OK, "reset after the NaN refusal");

    /* A corrupted buffer is refused. */
    bytes[size / 2] ^= 0x10;
    fmi3FMUState bad = NULL;
    CHECK(F.DeserializeFMUState(d, bytes, size, &bad) == fmi3Error && !bad,
          "corrupt state refused");
    CHECK(F.FreeFMUState(d, &loaded) == fmi3OK && loaded == NULL, "free state");
    CHECK(F.Reset(d) == fmi3OK, "reset after error");

    /* What the FMU does not provide says no. */
    CHECK(F.EnterConfigurationMode(d) == fmi3Error, "configuration mode");
    CHECK(F.Reset(d) == fmi3OK, "reset");
    CHECK(F.EnterStepMode(d) == fmi3Error, "step mode without event mode");
    F.FreeInstance(d);

    /* Reset: a fresh run, bit for bit. */
    CHECK(F.Reset(c) == fmi3OK, "reset");
    initialize(c, &r);
    memset(second, 0, n * sizeof *second);
    simulate(c, &r, 0, r.steps, second);
    CHECK(memcmp(first, second, n * sizeof *first) == 0,
          "reset reproduces the run");
    CHECK(F.Terminate(c) == fmi3OK, "terminate");
    CHECK(F.FreeFMUState(c, &saved) == fmi3OK, "free state");
    F.FreeInstance(c);

    const char *me = getenv("COSIM_ME");
    if (me && strcmp(me, "1") == 0)
        model_exchange(token);

    free(bytes);
    free(first);
    free(second);
    close_library();
    printf("cosim3: %d steps of %g s, %zu outputs, %d failures\n", r.steps,
           r.h, r.n_out, failures);
    return failures ? 1 : 0;
}

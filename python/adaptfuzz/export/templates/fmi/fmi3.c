{#- The FMI 3.0 co-simulation functions (no event mode) around the exported controller, with the
    types declared as the standard defines them (fmi3PlatformTypes.h, fmi3FunctionTypes.h) unless
    -D<PREFIX>_FMI_HEADERS includes the standard's fmi3Functions.h. Memory: FMI 3.0 has no
    allocation callbacks, so instances and saved states come from calloc. The functions this FMU
    does not provide are fmi3_absent.c. -#}
{% include "fmi/common.c" %}

#include <stdbool.h>
#include <stdint.h>
#include <stdlib.h>

#ifdef {{ PFX }}_FMI_HEADERS
#include "fmi3Functions.h"
#else
typedef void *fmi3Instance;
typedef void *fmi3InstanceEnvironment;
typedef void *fmi3FMUState;
typedef uint32_t fmi3ValueReference;
typedef float fmi3Float32;
typedef double fmi3Float64;
typedef int8_t fmi3Int8;
typedef uint8_t fmi3UInt8;
typedef int16_t fmi3Int16;
typedef uint16_t fmi3UInt16;
typedef int32_t fmi3Int32;
typedef uint32_t fmi3UInt32;
typedef int64_t fmi3Int64;
typedef uint64_t fmi3UInt64;
typedef bool fmi3Boolean;
typedef char fmi3Char;
typedef const fmi3Char *fmi3String;
typedef uint8_t fmi3Byte;
typedef const fmi3Byte *fmi3Binary;
typedef bool fmi3Clock;
typedef enum { fmi3OK, fmi3Warning, fmi3Discard, fmi3Error, fmi3Fatal } fmi3Status;
typedef enum { fmi3Independent, fmi3Constant, fmi3Fixed, fmi3Tunable, fmi3Discrete, fmi3Dependent } fmi3DependencyKind;
typedef enum { fmi3IntervalNotYetKnown, fmi3IntervalUnchanged, fmi3IntervalChanged } fmi3IntervalQualifier;
typedef void (*fmi3LogMessageCallback)(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String);
typedef void (*fmi3IntermediateUpdateCallback)(fmi3InstanceEnvironment, fmi3Float64, fmi3Boolean, fmi3Boolean, fmi3Boolean,
                                               fmi3Boolean, fmi3Boolean *, fmi3Float64 *);
typedef void (*fmi3ClockUpdateCallback)(fmi3InstanceEnvironment);
typedef void (*fmi3LockPreemptionCallback)(void);
typedef void (*fmi3UnlockPreemptionCallback)(void);
#endif

typedef struct {
    {{ pfx }}_data d;
    fmi3InstanceEnvironment env;
    fmi3LogMessageCallback log;
    int logging;
} {{ pfx }}_instance;

static void {{ pfx }}_log(const {{ pfx }}_instance *c, const char *message)
{
    if (c->log != NULL) {
        c->log(c->env, fmi3Error, "logStatusError", message);
    }
}

{{ PFX }}_EXPORT const char *fmi3GetVersion(void)
{
    return "3.0";
}

{{ PFX }}_EXPORT fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories, const fmi3String categories[])
{
    (void)nCategories;
    (void)categories;
    if (instance == NULL) {
        return fmi3Error;
    }
    (({{ pfx }}_instance *)instance)->logging = loggingOn ? 1 : 0;
    return fmi3OK;
}

{{ PFX }}_EXPORT fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath,
                                                     fmi3Boolean visible, fmi3Boolean loggingOn, fmi3InstanceEnvironment instanceEnvironment,
                                                     fmi3LogMessageCallback logMessage)
{
    (void)instanceName;
    (void)instantiationToken;
    (void)resourcePath;
    (void)visible;
    (void)loggingOn;
    if (logMessage != NULL) {
        logMessage(instanceEnvironment, fmi3Error, "logStatusError", "{{ pfx }}: co-simulation only");
    }
    return NULL;
}

{{ PFX }}_EXPORT fmi3Instance fmi3InstantiateCoSimulation(fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath,
                                                    fmi3Boolean visible, fmi3Boolean loggingOn, fmi3Boolean eventModeUsed,
                                                    fmi3Boolean earlyReturnAllowed, const fmi3ValueReference requiredIntermediateVariables[],
                                                    size_t nRequiredIntermediateVariables, fmi3InstanceEnvironment instanceEnvironment,
                                                    fmi3LogMessageCallback logMessage, fmi3IntermediateUpdateCallback intermediateUpdate)
{
    {{ pfx }}_instance *c;
    (void)instanceName;
    (void)instantiationToken;
    (void)resourcePath;
    (void)visible;
    (void)earlyReturnAllowed;
    (void)requiredIntermediateVariables;
    (void)nRequiredIntermediateVariables;
    (void)intermediateUpdate;
    if (eventModeUsed) {
        if (logMessage != NULL) {
            logMessage(instanceEnvironment, fmi3Error, "logStatusError", "{{ pfx }}: no event mode (hasEventMode is false)");
        }
        return NULL;
    }
    c = ({{ pfx }}_instance *)calloc(1, sizeof({{ pfx }}_instance));
    if (c == NULL) {
        return NULL;
    }
    c->env = instanceEnvironment;
    c->log = logMessage;
    c->logging = loggingOn ? 1 : 0;
    {{ pfx }}_defaults(&c->d);
    return c;
}

{{ PFX }}_EXPORT fmi3Instance fmi3InstantiateScheduledExecution(fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath,
                                                          fmi3Boolean visible, fmi3Boolean loggingOn, fmi3InstanceEnvironment instanceEnvironment,
                                                          fmi3LogMessageCallback logMessage, fmi3ClockUpdateCallback clockUpdate,
                                                          fmi3LockPreemptionCallback lockPreemption, fmi3UnlockPreemptionCallback unlockPreemption)
{
    (void)instanceName;
    (void)instantiationToken;
    (void)resourcePath;
    (void)visible;
    (void)loggingOn;
    (void)clockUpdate;
    (void)lockPreemption;
    (void)unlockPreemption;
    if (logMessage != NULL) {
        logMessage(instanceEnvironment, fmi3Error, "logStatusError", "{{ pfx }}: co-simulation only");
    }
    return NULL;
}

{{ PFX }}_EXPORT void fmi3FreeInstance(fmi3Instance instance)
{
    free(instance);
}

{{ PFX }}_EXPORT fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined, fmi3Float64 tolerance,
                                                  fmi3Float64 startTime, fmi3Boolean stopTimeDefined, fmi3Float64 stopTime)
{
    {{ pfx }}_instance *x = ({{ pfx }}_instance *)instance;
    (void)toleranceDefined;
    (void)tolerance;
    (void)stopTimeDefined;
    (void)stopTime;
    if (x == NULL || x->d.phase != PHASE_INSTANTIATED) {
        return fmi3Error;
    }
    x->d.t0 = startTime;
    x->d.t = startTime;
    x->d.phase = PHASE_INIT;
    return fmi3OK;
}

{{ PFX }}_EXPORT fmi3Status fmi3ExitInitializationMode(fmi3Instance instance)
{
    {{ pfx }}_instance *x = ({{ pfx }}_instance *)instance;
    if (x == NULL || x->d.phase != PHASE_INIT) {
        return fmi3Error;
    }
    x->d.u = {{ pfx }}_first_u(&x->d);
    x->d.phase = PHASE_STEPPING;
    return fmi3OK;
}

{{ PFX }}_EXPORT fmi3Status fmi3EnterStepMode(fmi3Instance instance)
{
    return instance != NULL ? fmi3OK : fmi3Error; /* after initialisation the FMU is in step mode */
}

{{ PFX }}_EXPORT fmi3Status fmi3Terminate(fmi3Instance instance)
{
    if (instance == NULL) {
        return fmi3Error;
    }
    (({{ pfx }}_instance *)instance)->d.phase = PHASE_TERMINATED;
    return fmi3OK;
}

{{ PFX }}_EXPORT fmi3Status fmi3Reset(fmi3Instance instance)
{
    if (instance == NULL) {
        return fmi3Error;
    }
    {{ pfx }}_defaults(&(({{ pfx }}_instance *)instance)->d);
    return fmi3OK;
}

{{ PFX }}_EXPORT fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                                     fmi3Float64 values[], size_t nValues)
{
    {{ pfx }}_instance *x = ({{ pfx }}_instance *)instance;
    size_t k, pos = 0;
    int i;
    if (x == NULL) {
        return fmi3Error;
    }
    for (k = 0; k < nValueReferences; ++k) {
        const fmi3ValueReference vr = valueReferences[k];
        if (vr == (fmi3ValueReference){{ PFX }}_N_BLOCKS && pos < nValues) { /* time */
            values[pos++] = x->d.t;
            continue;
        }
        if (vr >= (fmi3ValueReference){{ PFX }}_N_BLOCKS || pos + (size_t){{ pfx }}_count[vr] > nValues) {
            {{ pfx }}_log(x, "fmi3GetFloat64: unknown value reference, or too few values");
            return fmi3Error;
        }
        for (i = 0; i < {{ pfx }}_count[vr]; ++i) {
            (void){{ pfx }}_get(&x->d, (int)vr, i, &values[pos++]);
        }
    }
    return pos == nValues ? fmi3OK : fmi3Error;
}

{{ PFX }}_EXPORT fmi3Status fmi3SetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences,
                                     const fmi3Float64 values[], size_t nValues)
{
    {{ pfx }}_instance *x = ({{ pfx }}_instance *)instance;
    size_t k, pos = 0;
    int i, code;
    if (x == NULL) {
        return fmi3Error;
    }
    for (k = 0; k < nValueReferences; ++k) {
        const fmi3ValueReference vr = valueReferences[k];
        if (vr >= (fmi3ValueReference){{ PFX }}_N_BLOCKS || pos + (size_t){{ pfx }}_count[vr] > nValues) {
            {{ pfx }}_log(x, "fmi3SetFloat64: unknown value reference, or too few values");
            return fmi3Error;
        }
        for (i = 0; i < {{ pfx }}_count[vr]; ++i) {
            code = {{ pfx }}_set(&x->d, (int)vr, i, values[pos++]);
            if (code != 0) {
                {{ pfx }}_log(x, {{ pfx }}_set_message(code));
                return fmi3Error;
            }
        }
    }
    return pos == nValues ? fmi3OK : fmi3Error;
}

{{ PFX }}_EXPORT fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance instance, fmi3ValueReference valueReference, size_t *nDependencies)
{
    (void)valueReference;
    if (instance == NULL || nDependencies == NULL) {
        return fmi3Error;
    }
    *nDependencies = 0; /* u depends on no input at the same instant (sampled at the step's start) */
    return fmi3OK;
}

{{ PFX }}_EXPORT fmi3Status fmi3GetVariableDependencies(fmi3Instance instance, fmi3ValueReference dependent, size_t elementIndicesOfDependent[],
                                                  fmi3ValueReference independents[], size_t elementIndicesOfIndependents[],
                                                  fmi3DependencyKind dependencyKinds[], size_t nDependencies)
{
    (void)dependent;
    (void)elementIndicesOfDependent;
    (void)independents;
    (void)elementIndicesOfIndependents;
    (void)dependencyKinds;
    return (instance != NULL && nDependencies == 0) ? fmi3OK : fmi3Error;
}

{{ PFX }}_EXPORT fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *FMUState)
{
    {{ pfx }}_instance *x = ({{ pfx }}_instance *)instance;
    {{ pfx }}_data *s;
    if (x == NULL || FMUState == NULL) {
        return fmi3Error;
    }
    s = ({{ pfx }}_data *)*FMUState;
    if (s == NULL) {
        s = ({{ pfx }}_data *)calloc(1, sizeof({{ pfx }}_data));
        if (s == NULL) {
            {{ pfx }}_log(x, "fmi3GetFMUState: out of memory");
            return fmi3Error;
        }
    }
    memcpy(s, &x->d, sizeof *s);
    *FMUState = s;
    return fmi3OK;
}

{{ PFX }}_EXPORT fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState FMUState)
{
    {{ pfx }}_instance *x = ({{ pfx }}_instance *)instance;
    if (x == NULL || FMUState == NULL) {
        return fmi3Error;
    }
    memcpy(&x->d, FMUState, sizeof x->d);
    return fmi3OK;
}

{{ PFX }}_EXPORT fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *FMUState)
{
    if (instance == NULL || FMUState == NULL) {
        return fmi3Error;
    }
    free(*FMUState);
    *FMUState = NULL;
    return fmi3OK;
}

{{ PFX }}_EXPORT fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState FMUState, size_t *size)
{
    (void)FMUState;
    if (instance == NULL || size == NULL) {
        return fmi3Error;
    }
    *size = sizeof({{ pfx }}_saved);
    return fmi3OK;
}

{{ PFX }}_EXPORT fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState FMUState, fmi3Byte serializedState[], size_t size)
{
    if (instance == NULL || FMUState == NULL || serializedState == NULL || size < sizeof({{ pfx }}_saved)) {
        return fmi3Error;
    }
    {{ pfx }}_pack((const {{ pfx }}_data *)FMUState, serializedState);
    return fmi3OK;
}

{{ PFX }}_EXPORT fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte serializedState[], size_t size, fmi3FMUState *FMUState)
{
    {{ pfx }}_instance *x = ({{ pfx }}_instance *)instance;
    {{ pfx }}_data d, *s;
    if (x == NULL || serializedState == NULL || FMUState == NULL) {
        return fmi3Error;
    }
    if ({{ pfx }}_unpack(serializedState, size, &d) != 0) {
        {{ pfx }}_log(x, "fmi3DeserializeFMUState: not a state of this FMU");
        return fmi3Error;
    }
    s = ({{ pfx }}_data *)*FMUState;
    if (s == NULL) {
        s = ({{ pfx }}_data *)calloc(1, sizeof({{ pfx }}_data));
        if (s == NULL) {
            return fmi3Error;
        }
    }
    memcpy(s, &d, sizeof *s);
    *FMUState = s;
    return fmi3OK;
}

{{ PFX }}_EXPORT fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint, fmi3Float64 communicationStepSize,
                                 fmi3Boolean noSetFMUStatePriorToCurrentPoint, fmi3Boolean *eventHandlingNeeded,
                                 fmi3Boolean *terminateSimulation, fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime)
{
    {{ pfx }}_instance *x = ({{ pfx }}_instance *)instance;
    (void)noSetFMUStatePriorToCurrentPoint;
    if (x == NULL || x->d.phase != PHASE_STEPPING || !(communicationStepSize >= 0.0)) {
        if (x != NULL) {
            {{ pfx }}_log(x, "fmi3DoStep: not initialised, or a negative step");
        }
        return fmi3Error;
    }
    {{ pfx }}_advance(&x->d, currentCommunicationPoint, communicationStepSize);
    if (eventHandlingNeeded != NULL) {
        *eventHandlingNeeded = false;
    }
    if (terminateSimulation != NULL) {
        *terminateSimulation = false;
    }
    if (earlyReturn != NULL) {
        *earlyReturn = false;
    }
    if (lastSuccessfulTime != NULL) {
        *lastSuccessfulTime = x->d.t;
    }
    return fmi3OK;
}

{% include "fmi/fmi3_absent.c" %}

{#- The FMI 2.0 co-simulation functions around the exported controller. The FMI types and prototypes
    are declared as the standard defines them (fmi2TypesPlatform.h, fmi2FunctionTypes.h,
    fmi2Functions.h); compiled with -D<PREFIX>_FMI_HEADERS the file includes the standard's headers
    instead, so that the compiler checks every definition against them. -#}
{% include "fmi/common.c" %}

#ifdef {{ PFX }}_FMI_HEADERS
#include "fmi2Functions.h"
#else
typedef void *fmi2Component;
typedef void *fmi2ComponentEnvironment;
typedef void *fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef char fmi2Char;
typedef const fmi2Char *fmi2String;
typedef char fmi2Byte;
#define fmi2True 1
#define fmi2False 0
typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;
typedef enum { fmi2DoStepStatus, fmi2PendingStatus, fmi2LastSuccessfulTime, fmi2Terminated } fmi2StatusKind;
typedef void (*fmi2CallbackLogger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
typedef void *(*fmi2CallbackAllocateMemory)(size_t, size_t);
typedef void (*fmi2CallbackFreeMemory)(void *);
typedef void (*fmi2StepFinished)(fmi2ComponentEnvironment, fmi2Status);
typedef struct {
    const fmi2CallbackLogger logger;
    const fmi2CallbackAllocateMemory allocateMemory;
    const fmi2CallbackFreeMemory freeMemory;
    const fmi2StepFinished stepFinished;
    const fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;
#endif

typedef struct {
    {{ pfx }}_data d;
    fmi2CallbackFunctions cb;
    int logging;
    char instance[64];
} {{ pfx }}_instance;

static void {{ pfx }}_log(const {{ pfx }}_instance *c, const char *message)
{
    if (c->cb.logger != NULL) {
        c->cb.logger(c->cb.componentEnvironment, c->instance, fmi2Error, "logStatusError", "%s", message);
    }
}

static const unsigned int {{ pfx }}_first[{{ PFX }}_N_BLOCKS] = { {{- firsts|join(', ') -}} };

/* the block and element of an FMI 2.0 value reference; 0, or -1 when there is none */
static int {{ pfx }}_find(fmi2ValueReference vr, int *b, int *i)
{
    int k;
    for (k = 0; k < {{ PFX }}_N_BLOCKS; ++k) {
        if (vr >= {{ pfx }}_first[k] && vr < {{ pfx }}_first[k] + (unsigned int){{ pfx }}_count[k]) {
            *b = k;
            *i = (int)(vr - {{ pfx }}_first[k]);
            return 0;
        }
    }
    return -1;
}

{{ PFX }}_EXPORT const char *fmi2GetTypesPlatform(void)
{
    return "default";
}

{{ PFX }}_EXPORT const char *fmi2GetVersion(void)
{
    return "2.0";
}

{{ PFX }}_EXPORT fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories, const fmi2String categories[])
{
    (void)nCategories;
    (void)categories;
    if (c == NULL) {
        return fmi2Error;
    }
    (({{ pfx }}_instance *)c)->logging = loggingOn ? 1 : 0;
    return fmi2OK;
}

{{ PFX }}_EXPORT fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                                         fmi2String fmuResourceLocation, const fmi2CallbackFunctions *functions,
                                         fmi2Boolean visible, fmi2Boolean loggingOn)
{
    {{ pfx }}_instance *c;
    (void)fmuGUID;
    (void)fmuResourceLocation;
    (void)visible;
    if (functions == NULL || functions->allocateMemory == NULL || functions->freeMemory == NULL || fmuType != fmi2CoSimulation) {
        if (functions != NULL && functions->logger != NULL) {
            functions->logger(functions->componentEnvironment, instanceName, fmi2Error, "logStatusError",
                              "{{ pfx }}: co-simulation only, with allocateMemory and freeMemory callbacks");
        }
        return NULL;
    }
    c = ({{ pfx }}_instance *)functions->allocateMemory(1, sizeof({{ pfx }}_instance));
    if (c == NULL) {
        return NULL;
    }
    memcpy((void *)&c->cb, functions, sizeof c->cb);
    c->logging = loggingOn ? 1 : 0;
    if (instanceName != NULL) {
        strncpy(c->instance, instanceName, sizeof c->instance - 1);
    }
    c->instance[sizeof c->instance - 1] = '\0';
    {{ pfx }}_defaults(&c->d);
    return c;
}

{{ PFX }}_EXPORT void fmi2FreeInstance(fmi2Component c)
{
    if (c != NULL) {
        (({{ pfx }}_instance *)c)->cb.freeMemory(c);
    }
}

{{ PFX }}_EXPORT fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                                          fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime)
{
    {{ pfx }}_instance *x = ({{ pfx }}_instance *)c;
    (void)toleranceDefined;
    (void)tolerance;
    (void)stopTimeDefined;
    (void)stopTime;
    if (x == NULL || x->d.phase != PHASE_INSTANTIATED) {
        return fmi2Error;
    }
    x->d.t0 = startTime;
    x->d.t = startTime;
    return fmi2OK;
}

{{ PFX }}_EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component c)
{
    {{ pfx }}_instance *x = ({{ pfx }}_instance *)c;
    if (x == NULL || x->d.phase != PHASE_INSTANTIATED) {
        return fmi2Error;
    }
    x->d.phase = PHASE_INIT;
    return fmi2OK;
}

{{ PFX }}_EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component c)
{
    {{ pfx }}_instance *x = ({{ pfx }}_instance *)c;
    if (x == NULL || x->d.phase != PHASE_INIT) {
        return fmi2Error;
    }
    x->d.u = {{ pfx }}_first_u(&x->d);
    x->d.phase = PHASE_STEPPING;
    return fmi2OK;
}

{{ PFX }}_EXPORT fmi2Status fmi2Terminate(fmi2Component c)
{
    if (c == NULL) {
        return fmi2Error;
    }
    (({{ pfx }}_instance *)c)->d.phase = PHASE_TERMINATED;
    return fmi2OK;
}

{{ PFX }}_EXPORT fmi2Status fmi2Reset(fmi2Component c)
{
    if (c == NULL) {
        return fmi2Error;
    }
    {{ pfx }}_defaults(&(({{ pfx }}_instance *)c)->d);
    return fmi2OK;
}

{{ PFX }}_EXPORT fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[])
{
    {{ pfx }}_instance *x = ({{ pfx }}_instance *)c;
    size_t k;
    int b, i;
    if (x == NULL || (nvr > 0 && (vr == NULL || value == NULL))) {
        return fmi2Error;
    }
    for (k = 0; k < nvr; ++k) {
        if ({{ pfx }}_find(vr[k], &b, &i) != 0 || {{ pfx }}_get(&x->d, b, i, &value[k]) != 0) {
            {{ pfx }}_log(x, "fmi2GetReal: unknown value reference");
            return fmi2Error;
        }
    }
    return fmi2OK;
}

{{ PFX }}_EXPORT fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[])
{
    {{ pfx }}_instance *x = ({{ pfx }}_instance *)c;
    size_t k;
    int b, i, code;
    if (x == NULL || (nvr > 0 && (vr == NULL || value == NULL))) {
        return fmi2Error;
    }
    for (k = 0; k < nvr; ++k) {
        code = {{ pfx }}_find(vr[k], &b, &i) != 0 ? -1 : {{ pfx }}_set(&x->d, b, i, value[k]);
        if (code != 0) {
            {{ pfx }}_log(x, {{ pfx }}_set_message(code));
            return fmi2Error;
        }
    }
    return fmi2OK;
}

{# the variable types the FMU has none of: OK for an empty list only #}
{% for kind in ("Integer", "Boolean", "String") %}
{% for verb, const in (("Get", ""), ("Set", "const ")) %}
{{ PFX }}_EXPORT fmi2Status fmi2{{ verb }}{{ kind }}(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, {{ const }}fmi2{{ kind }} value[])
{
    (void)vr;
    (void)value;
    return (c != NULL && nvr == 0) ? fmi2OK : fmi2Error; /* no {{ kind }} variables */
}

{% endfor %}
{% endfor %}
{{ PFX }}_EXPORT fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *FMUstate)
{
    {{ pfx }}_instance *x = ({{ pfx }}_instance *)c;
    {{ pfx }}_data *s;
    if (x == NULL || FMUstate == NULL) {
        return fmi2Error;
    }
    s = ({{ pfx }}_data *)*FMUstate;
    if (s == NULL) {
        s = ({{ pfx }}_data *)x->cb.allocateMemory(1, sizeof({{ pfx }}_data));
        if (s == NULL) {
            {{ pfx }}_log(x, "fmi2GetFMUstate: out of memory");
            return fmi2Error;
        }
    }
    memcpy(s, &x->d, sizeof *s);
    *FMUstate = s;
    return fmi2OK;
}

{{ PFX }}_EXPORT fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate)
{
    {{ pfx }}_instance *x = ({{ pfx }}_instance *)c;
    if (x == NULL || FMUstate == NULL) {
        return fmi2Error;
    }
    memcpy(&x->d, FMUstate, sizeof x->d);
    return fmi2OK;
}

{{ PFX }}_EXPORT fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *FMUstate)
{
    {{ pfx }}_instance *x = ({{ pfx }}_instance *)c;
    if (x == NULL || FMUstate == NULL) {
        return fmi2Error;
    }
    if (*FMUstate != NULL) {
        x->cb.freeMemory(*FMUstate);
        *FMUstate = NULL;
    }
    return fmi2OK;
}

{{ PFX }}_EXPORT fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t *size)
{
    (void)FMUstate;
    if (c == NULL || size == NULL) {
        return fmi2Error;
    }
    *size = sizeof({{ pfx }}_saved);
    return fmi2OK;
}

{{ PFX }}_EXPORT fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte serializedState[], size_t size)
{
    if (c == NULL || FMUstate == NULL || serializedState == NULL || size < sizeof({{ pfx }}_saved)) {
        return fmi2Error;
    }
    {{ pfx }}_pack((const {{ pfx }}_data *)FMUstate, (unsigned char *)serializedState);
    return fmi2OK;
}

{{ PFX }}_EXPORT fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[], size_t size, fmi2FMUstate *FMUstate)
{
    {{ pfx }}_instance *x = ({{ pfx }}_instance *)c;
    {{ pfx }}_data d, *s;
    if (x == NULL || serializedState == NULL || FMUstate == NULL) {
        return fmi2Error;
    }
    if ({{ pfx }}_unpack((const unsigned char *)serializedState, size, &d) != 0) {
        {{ pfx }}_log(x, "fmi2DeSerializeFMUstate: not a state of this FMU");
        return fmi2Error;
    }
    s = ({{ pfx }}_data *)*FMUstate;
    if (s == NULL) {
        s = ({{ pfx }}_data *)x->cb.allocateMemory(1, sizeof({{ pfx }}_data));
        if (s == NULL) {
            return fmi2Error;
        }
    }
    memcpy(s, &d, sizeof *s);
    *FMUstate = s;
    return fmi2OK;
}

{{ PFX }}_EXPORT fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown_ref[], size_t nUnknown,
                                                   const fmi2ValueReference vKnown_ref[], size_t nKnown,
                                                   const fmi2Real dvKnown[], fmi2Real dvUnknown[])
{
    (void)vUnknown_ref;
    (void)nUnknown;
    (void)vKnown_ref;
    (void)nKnown;
    (void)dvKnown;
    (void)dvUnknown;
    if (c != NULL) {
        {{ pfx }}_log(({{ pfx }}_instance *)c, "fmi2GetDirectionalDerivative: not provided");
    }
    return fmi2Error;
}

{{ PFX }}_EXPORT fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                                  const fmi2Integer order[], const fmi2Real value[])
{
    (void)vr;
    (void)nvr;
    (void)order;
    (void)value;
    if (c != NULL) {
        {{ pfx }}_log(({{ pfx }}_instance *)c, "fmi2SetRealInputDerivatives: inputs are sampled, not interpolated");
    }
    return fmi2Error;
}

{{ PFX }}_EXPORT fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                                   const fmi2Integer order[], fmi2Real value[])
{
    (void)vr;
    (void)nvr;
    (void)order;
    (void)value;
    if (c != NULL) {
        {{ pfx }}_log(({{ pfx }}_instance *)c, "fmi2GetRealOutputDerivatives: u is piecewise constant");
    }
    return fmi2Error;
}

{{ PFX }}_EXPORT fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                                 fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    {{ pfx }}_instance *x = ({{ pfx }}_instance *)c;
    (void)noSetFMUStatePriorToCurrentPoint;
    if (x == NULL || x->d.phase != PHASE_STEPPING || !(communicationStepSize >= 0.0)) {
        if (x != NULL) {
            {{ pfx }}_log(x, "fmi2DoStep: not initialised, or a negative step");
        }
        return fmi2Error;
    }
    {{ pfx }}_advance(&x->d, currentCommunicationPoint, communicationStepSize);
    return fmi2OK;
}

{{ PFX }}_EXPORT fmi2Status fmi2CancelStep(fmi2Component c)
{
    (void)c;
    return fmi2Error; /* fmi2DoStep always completes */
}

{{ PFX }}_EXPORT fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value)
{
    if (c == NULL || value == NULL || s != fmi2DoStepStatus) {
        return fmi2Discard;
    }
    *value = fmi2OK;
    return fmi2OK;
}

{{ PFX }}_EXPORT fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value)
{
    if (c == NULL || value == NULL || s != fmi2LastSuccessfulTime) {
        return fmi2Discard;
    }
    *value = (({{ pfx }}_instance *)c)->d.t;
    return fmi2OK;
}

{{ PFX }}_EXPORT fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value)
{
    (void)c;
    (void)s;
    (void)value;
    return fmi2Discard;
}

{{ PFX }}_EXPORT fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value)
{
    if (c == NULL || value == NULL || s != fmi2Terminated) {
        return fmi2Discard;
    }
    *value = (({{ pfx }}_instance *)c)->d.phase == PHASE_TERMINATED ? fmi2True : fmi2False;
    return fmi2OK;
}

{{ PFX }}_EXPORT fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value)
{
    (void)c;
    (void)s;
    (void)value;
    return fmi2Discard;
}

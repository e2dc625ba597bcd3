{#- The FMI 3.0 functions this FMU does not provide (no such variables, no events, no clocks, no
    derivatives; model exchange and scheduled execution, which instantiation refuses), each with
    its parameters after the instance. Each returns fmi3OK for an empty request where the standard
    allows one, else fmi3Error. -#}
{% macro absent(fname, params="") %}
{{ PFX }}_EXPORT fmi3Status {{ fname }}(fmi3Instance instance{% if params %}, {{ params }}{% endif %})
{
{% for p in (params.split(", ") if params else []) %}
    (void){{ (p.split()|last).replace("[]", "").lstrip("*") }};
{% endfor %}
{% if "nValueReferences" in params %}
    return (instance != NULL && nValueReferences == 0) ? fmi3OK : fmi3Error;
{% else %}
    if (instance != NULL) {
        {{ pfx }}_log(({{ pfx }}_instance *)instance, "{{ fname }}: not provided");
    }
    return fmi3Error;
{% endif %}
}

{% endmacro %}
{% set vr = "const fmi3ValueReference valueReferences[], size_t nValueReferences" %}
{% set types = ("Float32", "Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32", "Int64", "UInt64", "Boolean", "String") %}
{% for t in types %}
{{ absent("fmi3Get" ~ t, vr ~ ", fmi3" ~ t ~ " values[], size_t nValues") -}}
{% endfor %}
{% for t in types %}
{{ absent("fmi3Set" ~ t, vr ~ ", const fmi3" ~ t ~ " values[], size_t nValues") -}}
{% endfor %}
{{ absent("fmi3GetBinary", vr ~ ", size_t valueSizes[], fmi3Binary values[], size_t nValues") -}}
{{ absent("fmi3SetBinary", vr ~ ", const size_t valueSizes[], const fmi3Binary values[], size_t nValues") -}}
{{ absent("fmi3GetClock", vr ~ ", fmi3Clock values[]") -}}
{{ absent("fmi3SetClock", vr ~ ", const fmi3Clock values[]") -}}
{{ absent("fmi3GetIntervalDecimal", vr ~ ", fmi3Float64 intervals[], fmi3IntervalQualifier qualifiers[]") -}}
{{ absent("fmi3GetIntervalFraction", vr ~ ", fmi3UInt64 counters[], fmi3UInt64 resolutions[], fmi3IntervalQualifier qualifiers[]") -}}
{{ absent("fmi3GetShiftDecimal", vr ~ ", fmi3Float64 shifts[]") -}}
{{ absent("fmi3GetShiftFraction", vr ~ ", fmi3UInt64 counters[], fmi3UInt64 resolutions[]") -}}
{{ absent("fmi3SetIntervalDecimal", vr ~ ", const fmi3Float64 intervals[]") -}}
{{ absent("fmi3SetIntervalFraction", vr ~ ", const fmi3UInt64 counters[], const fmi3UInt64 resolutions[]") -}}
{{ absent("fmi3SetShiftDecimal", vr ~ ", const fmi3Float64 shifts[]") -}}
{{ absent("fmi3SetShiftFraction", vr ~ ", const fmi3UInt64 counters[], const fmi3UInt64 resolutions[]") -}}
{{ absent("fmi3GetOutputDerivatives", vr ~ ", const fmi3Int32 orders[], fmi3Float64 values[], size_t nValues") -}}
{{ absent("fmi3GetDirectionalDerivative", "const fmi3ValueReference unknowns[], size_t nUnknowns, const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[], size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity") -}}
{{ absent("fmi3GetAdjointDerivative", "const fmi3ValueReference unknowns[], size_t nUnknowns, const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[], size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity") -}}
{{ absent("fmi3EnterEventMode") -}}
{{ absent("fmi3EnterConfigurationMode") -}}
{{ absent("fmi3ExitConfigurationMode") -}}
{{ absent("fmi3EvaluateDiscreteStates") -}}
{{ absent("fmi3UpdateDiscreteStates", "fmi3Boolean *discreteStatesNeedUpdate, fmi3Boolean *terminateSimulation, fmi3Boolean *nominalsOfContinuousStatesChanged, fmi3Boolean *valuesOfContinuousStatesChanged, fmi3Boolean *nextEventTimeDefined, fmi3Float64 *nextEventTime") -}}
{# model exchange and scheduled execution: instantiation refuses them, the functions exist #}
{{ absent("fmi3EnterContinuousTimeMode") -}}
{{ absent("fmi3CompletedIntegratorStep", "fmi3Boolean noSetFMUStatePriorToCurrentPoint, fmi3Boolean *enterEventMode, fmi3Boolean *terminateSimulation") -}}
{{ absent("fmi3SetTime", "fmi3Float64 time") -}}
{{ absent("fmi3SetContinuousStates", "const fmi3Float64 continuousStates[], size_t nContinuousStates") -}}
{{ absent("fmi3GetContinuousStateDerivatives", "fmi3Float64 derivatives[], size_t nContinuousStates") -}}
{{ absent("fmi3GetEventIndicators", "fmi3Float64 eventIndicators[], size_t nEventIndicators") -}}
{{ absent("fmi3GetContinuousStates", "fmi3Float64 continuousStates[], size_t nContinuousStates") -}}
{{ absent("fmi3GetNominalsOfContinuousStates", "fmi3Float64 nominals[], size_t nContinuousStates") -}}
{{ absent("fmi3GetNumberOfEventIndicators", "size_t *nEventIndicators") -}}
{{ absent("fmi3GetNumberOfContinuousStates", "size_t *nContinuousStates") -}}
{{ absent("fmi3ActivateModelPartition", "fmi3ValueReference clockReference, fmi3Float64 activationTime") -}}

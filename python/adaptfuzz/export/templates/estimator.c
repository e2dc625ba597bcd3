{#- The error estimator of a position-only measurement and the exported step that runs it before
    the controller's (crates/core/src/control/estimator.rs `estimate`: the same operations in the
    same order). #}

/* Position-only measurement: e_2 .. e_n estimated from e_1. */
{% if est_kind == "difference" %}
/* filtered difference: d_k = (tau d_k-1 + (v_k - v_k-1)) / (tau + Ts) */
static const {{ R }} {{ P }}_(est_tau) = {{ lit(est_tau) }};
{% else %}
/* high-gain observer: xi_i += Ts (xi_i+1 + g_i (e_1 - xi_1)), g_i = alpha_i / epsilon^i */
static const {{ R }} {{ P }}_(est_eps) = {{ lit(est_eps) }};
static const {{ R }} {{ P }}_(est_gain)[{{ N }}] = {{ table(est_gain) }};
{% endif %}

/* One control period of the estimator into eh: e_1 as measured and the estimates. Returns 0, or
 * -1 (state unchanged) when e_1 is not finite or Ts is too long for the observer. */
static int {{ P }}_(estimate)({{ prefix }}_state *state, const {{ R }} e[{{ N }}], {{ R }} ts, {{ R }} eh[{{ N }}])
{
    int j;
    if (!isfinite(e[0])) {
        return -1;
    }
{% if est_kind == "difference" %}
    state->est_x[0] = e[0];
    for (j = 1; j < {{ N }}; ++j) {
        const {{ R }} v = state->est_x[j - 1];
        state->est_x[j] = state->est_started ? ({{ P }}_(est_tau) * state->est_x[j] + (v - state->est_prev[j - 1])) / ({{ P }}_(est_tau) + ts) : {{ ZERO }};
        state->est_prev[j - 1] = v;
    }
    for (j = 0; j < {{ N }}; ++j) {
        eh[j] = state->est_x[j];
    }
{% else %}
    if (!state->est_started) {
        if (!(ts < {{ P }}_(est_eps))) {
            return -1; /* the observer's Euler step needs Ts < epsilon */
        }
        state->est_x[0] = e[0];
    } else {
        const {{ R }} innov = e[0] - state->est_x[0];
        for (j = 0; j < {{ N }} - 1; ++j) {
            state->est_x[j] += ts * (state->est_x[j + 1] + {{ P }}_(est_gain)[j] * innov);
        }
        state->est_x[{{ N }} - 1] += ts * ({{ P }}_(est_gain)[{{ N }} - 1] * innov);
    }
    for (j = 0; j < {{ N }}; ++j) {
        eh[j] = state->est_x[j];
    }
    eh[0] = e[0];
{% endif %}
    state->est_started = 1;
    return 0;
}

{{ R }} {{ prefix }}_step({{ prefix }}_state *state, const {{ R }} e[{{ N }}], {{ R }} ts)
{
    {{ R }} eh[{{ N }}];
    if ({{ P }}_(estimate)(state, e, ts, eh) != 0) {
        return ({{ R }})NAN;
    }
    return {{ P }}_(step_on)(state, eh, ts);
}

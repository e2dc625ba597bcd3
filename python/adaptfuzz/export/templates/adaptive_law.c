{#- The adaptive law of one control period (Algorithm 1, step 6; crates/core/src/control/law.rs
    `output_and_step`): u at the current Theta-hat, the leakage at that Theta-hat, Theta-hat +=
    Gamma Psi-hat (-g Ts) with g the modification's E1, then back onto the projection set. The
    one template of the Theta-hat update: the C export and the FMU (whose tunable parameters are
    fields of the state: `par`) both render it. Needs idx, w, e1, u, s, c and ts in scope.
    The pure law (kind "none") has no leakage, dead zone or projection; it adds each consequent
    to u in the update's pass, before it moves: the firing rules are distinct cells (a repeated
    index carries weight 0), so u and Theta-hat are those of the two passes. -#}
{% if kind != "none" %}
    for (c = 0; c < {{ corners }}; ++c) {
        u += w[c] * state->theta[idx[c]];
    }
{% endif %}
{% if kind in ("sigma", "switching-sigma", "e-modification") %}
    {
{% if kind == "switching-sigma" %}
        /* leakage at the current Theta-hat: 0 below threshold, rising linearly to sigma at 2 threshold */
        const {{ R }} rr = sqrt{{ f }}({{ P }}_(norm2)(state->theta)) / {{ par("threshold") }};
        const {{ R }} lk = rr <= {{ ONE }} ? {{ ZERO }} : (rr <= {{ TWO }} ? {{ par("sigma") }} * (rr - {{ ONE }}) : {{ par("sigma") }});
{% else %}
        /* leakage at the current Theta-hat */
        const {{ R }} lk = {% if kind == "sigma" %}{{ par("sigma") }}{% else %}{{ par("nu") }} * fabs{{ f }}(e1){% endif %};
{% endif %}
        if (lk != {{ ZERO }}) {
            const {{ R }} cl = lk * ts;
            int l;
            for (l = 0; l < {{ P }}_N_RULES; ++l) {
                state->theta[l] -= cl * {{ par("gamma") }}[l] * state->theta[l];
            }
        }
    }
{% endif %}
{% if kind == "dead-zone" %}
    {
        /* dead zone on E1: sign(E1) max(|E1| - width, 0) */
        const {{ R }} a = fabs{{ f }}(e1) - {{ par("width") }};
        s = -(a > {{ ZERO }} ? copysign{{ f }}(a, e1) : {{ ZERO }}) * ts;
    }
{% else %}
    s = -e1 * ts;
{% endif %}
    /* Theta-hat += Gamma Psi-hat s over the firing rules (eq. 16){% if kind == "none" %}; u sees each consequent before it moves{% endif %} */
    for (c = 0; c < {{ corners }}; ++c) {
        const {{ R }} th = state->theta[idx[c]];
{% if kind == "none" %}
        u += w[c] * th;
{% endif %}
        state->theta[idx[c]] = th + {{ par("gamma") }}[idx[c]] * w[c] * s;
    }
{% if kind == "projection" %}
    {
        /* back onto the ball ||Theta-hat|| <= radius */
        const {{ R }} nrm = sqrt{{ f }}({{ P }}_(norm2)(state->theta));
        if (nrm > {{ par("radius") }}) {
            const {{ R }} sc = {{ par("radius") }} / nrm;
            int l;
            for (l = 0; l < {{ P }}_N_RULES; ++l) {
                state->theta[l] *= sc;
            }
        }
    }
{% elif kind == "box" %}
    {
        /* back into the box lower <= Theta-hat <= upper */
        int l;
        for (l = 0; l < {{ P }}_N_RULES; ++l) {
            const {{ R }} t = state->theta[l];
            state->theta[l] = t < {{ par("lower") }}[l] ? {{ par("lower") }}[l] : (t > {{ par("upper") }}[l] ? {{ par("upper") }}[l] : t);
        }
    }
{% endif %}

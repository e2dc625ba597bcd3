/* The paper's closed loop hand-written in C: the floor the core is compared with in
 * benchmarks/bench_paper.py. Same maths as the core's sampled-data loop with one RK4 substep:
 * pendulum eq. (24) with hinge Stribeck friction (eq. 25), the disturbance 0.5 sin 2t plus a step
 * at 10 s evaluated at the RK4 stages (t, t + h/2, t + h; the value at t + h serves the next period
 * when its start is that instant to the bit), the reference x1* = (pi/6) sin t and its
 * derivative, the 5x5 triangular grid's regressor (the four firing rules), eq. (14) and (16), the
 * monitors E1 and V = E^T P E / 2, and the logs the core keeps (t, x, x*, e, u_cmd, u, E1, V and
 * Theta-hat on every row or on every THETA_EVERY-th, one array each, allocated per run). Tight:
 * constants and reciprocals hoisted out of the loop, one division per plant evaluation, one sincos
 * for the reference.
 *
 *     cc -O2 -o paper_loop benchmarks/c/paper_loop.c -lm && ./paper_loop 101 [THETA_EVERY]
 *
 * prints the median and the best ns per control step over the runs, in thread CPU time (the time the
 * thread ran: on a shared machine it leaves out the time other processes held the core) and in wall
 * time, then a checksum. */
#define _GNU_SOURCE
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define N_RULES 25

/* pendulum, Table 2, and its friction */
static const double MC = 1.0, MP = 0.1, L = 0.5, G = 9.8;
static const double FC = 0.01, FV = 0.005, FS = 0.005, VS = 0.1;

/* the constants of x2' = (g s - mp L x2^2 c s / m - tau / (mp L) + c u / m) / (L (4/3 - mp c^2 / m)) + d */
typedef struct { double g, a, inv_mpl, inv_m, b, l43, inv_vs; } Model;

static inline double accel(const Model *p, double x1, double x2, double u, double d) {
    double s, c;
    sincos(x1, &s, &c);
    double r = x2 * p->inv_vs;
    double sg = x2 > 0 ? 1.0 : (x2 < 0 ? -1.0 : 0.0);
    double tau = FC * sg + FV * x2 + FS * sg * exp(-r * r);
    double num = p->g * s - p->a * x2 * x2 * c * s - tau * p->inv_mpl + c * p->inv_m * u;
    return num / (p->l43 - p->b * c * c) + d;
}

/* the disturbance, an angular acceleration (rad/s^2) */
static inline double dist(double t) { return 0.5 * sin(2.0 * t) + (t >= 10.0 ? 0.5 : 0.0); }

/* the cell of a uniform 5-set triangular partition on [-span, span] (shoulders beyond): lower set
 * index and the upper set's membership */
static inline void cell(double x, double span, double inv_dx, int *i, double *w) {
    if (x <= -span) { *i = 0; *w = 0.0; return; }
    if (x >= span) { *i = 3; *w = 1.0; return; }
    double q = (x + span) * inv_dx;
    int k = (int)q;
    if (k > 3) k = 3;
    *i = k;
    *w = q - k;
}

typedef struct { double *t, *x, *r, *e, *u_cmd, *u, *e1, *v, *theta; } Logs;

static Logs logs_new(int rows, int theta_rows) {
    Logs g;
    g.t = malloc(sizeof(double) * rows); g.x = malloc(sizeof(double) * 2 * rows);
    g.r = malloc(sizeof(double) * 2 * rows); g.e = malloc(sizeof(double) * 2 * rows);
    g.u_cmd = malloc(sizeof(double) * rows); g.u = malloc(sizeof(double) * rows);
    g.e1 = malloc(sizeof(double) * rows); g.v = malloc(sizeof(double) * rows);
    g.theta = malloc(sizeof(double) * N_RULES * theta_rows);
    return g;
}

static void logs_free(Logs *g) {
    free(g->t); free(g->x); free(g->r); free(g->e); free(g->u_cmd); free(g->u); free(g->e1); free(g->v); free(g->theta);
}

/* one run of n control periods from theta (updated in place), Theta-hat logged on every
 * theta_every-th row; returns the final angle, or -1 on divergence */
static double run(int n, int theta_every, double *theta, Logs *g) {
    const double ts = 1e-3, h = ts, amp = M_PI / 6.0, gamma = 3000.0;
    /* P of poles (-5, -5) and Q = diag(100, 1); B = [0, 1]: E1 = p10 e1 + p11 e2 */
    const double p00 = 22.6, p01 = 2.0, p11 = 0.25;
    const double span0 = 0.5, span1 = 2.0, inv_dx0 = 2.0 / span0, inv_dx1 = 2.0 / span1;
    const double m = MC + MP;
    const Model p = {G, MP * L / m, 1.0 / (MP * L), 1.0 / m, MP * L / m, 4.0 / 3.0 * L, 1.0 / VS};
    const double gs = -gamma * ts, h2 = 0.5 * h, h6 = h / 6.0;
    double x0 = M_PI / 12.0, x1 = 0.0;
    /* the disturbance at the last stage, reused when the next period starts at that instant to
     * the bit (as the core does) */
    double t_end = -1.0, d_end = 0.0;
    for (int k = 0; k <= n; k++) {
        double t = k * ts, sr, cr;
        sincos(t, &sr, &cr);
        double r0 = amp * sr, r1 = amp * cr;
        double e1 = x0 - r0, e2 = x1 - r1;
        int i, j; double a, b;
        cell(e1, span0, inv_dx0, &i, &a);
        cell(e2, span1, inv_dx1, &j, &b);
        int l = i * 5 + j;
        double w00 = (1 - a) * (1 - b), w10 = a * (1 - b), w01 = (1 - a) * b, w11 = a * b;
        /* Theta-hat as used at t_k is logged before the update */
        if (k % theta_every == 0)
            memcpy(g->theta + (size_t)(k / theta_every) * N_RULES, theta, sizeof(double) * N_RULES);
        double u = w00 * theta[l] + w10 * theta[l + 5] + w01 * theta[l + 1] + w11 * theta[l + 6];
        double E1 = p01 * e1 + p11 * e2, s = gs * E1;
        double v = 0.5 * (p00 * e1 * e1 + 2.0 * p01 * e1 * e2 + p11 * e2 * e2);
        theta[l] += w00 * s; theta[l + 5] += w10 * s; theta[l + 1] += w01 * s; theta[l + 6] += w11 * s;
        g->t[k] = t; g->x[2 * k] = x0; g->x[2 * k + 1] = x1; g->r[2 * k] = r0; g->r[2 * k + 1] = r1;
        g->e[2 * k] = e1; g->e[2 * k + 1] = e2; g->u_cmd[k] = u; g->u[k] = u; g->e1[k] = E1; g->v[k] = v;
        if (k == n) break;
        /* RK4 over [t, t + h) with u held, the disturbance at each stage time */
        double dm = dist(t + h2), d0 = t == t_end ? d_end : dist(t);
        double a1 = accel(&p, x0, x1, u, d0);
        double z1 = x1 + h2 * a1;
        double a2 = accel(&p, x0 + h2 * x1, z1, u, dm);
        double z2 = x1 + h2 * a2;
        double a3 = accel(&p, x0 + h2 * z1, z2, u, dm);
        double z3 = x1 + h * a3;
        t_end = t + h;
        d_end = dist(t_end);
        double a4 = accel(&p, x0 + h * z2, z3, u, d_end);
        x0 += h6 * (x1 + 2.0 * (z1 + z2) + z3);
        x1 += h6 * (a1 + 2.0 * (a2 + a3) + a4);
        if (!isfinite(x0) || !isfinite(x1) || fabs(x0) > M_PI / 2) return -1.0;
    }
    return x0;
}

static int by_value(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double seconds(clockid_t clock) {
    struct timespec a;
    clock_gettime(clock, &a);
    return a.tv_sec + 1e-9 * a.tv_nsec;
}

int main(int argc, char **argv) {
    int reps = argc > 1 ? atoi(argv[1]) : 50, n = 20000, every = argc > 2 ? atoi(argv[2]) : 1;
    double cpu[1000], wall[1000], sink = 0;
    if (reps < 1) reps = 1;
    if (reps > 1000) reps = 1000;
    if (every < 1) every = 1;
    int theta_rows = (n + 1 + every - 1) / every;   /* the rows 0, every, 2 every, .. <= n */
    for (int r = 0; r < reps; r++) {
        double theta[N_RULES];
        for (int q = 0; q < N_RULES; q++) theta[q] = 0.01 * ((q * 7 % 11) / 5.0 - 1.0);
        double c0 = seconds(CLOCK_THREAD_CPUTIME_ID), w0 = seconds(CLOCK_MONOTONIC);
        Logs g = logs_new(n + 1, theta_rows);
        sink += run(n, every, theta, &g);
        sink += g.v[n / 2] + g.theta[(size_t)(theta_rows - 1) * N_RULES];
        logs_free(&g);
        wall[r] = (seconds(CLOCK_MONOTONIC) - w0) * 1e9 / n;
        cpu[r] = (seconds(CLOCK_THREAD_CPUTIME_ID) - c0) * 1e9 / n;
    }
    qsort(cpu, reps, sizeof(double), by_value);
    qsort(wall, reps, sizeof(double), by_value);
    printf("cpu %.2f %.2f wall %.2f %.2f %.17g\n", cpu[reps / 2], cpu[0], wall[reps / 2], wall[0], sink / reps);
    return 0;
}

/* The C-to-C benchmark: PyDy's generated C `evaluate()` (M, q', f) against kanesim's
 * generated `terms` (M, f, q') and `rhs` (with its sparse LDL^T solve), both called from
 * this C program through an ordinary (not inlined) call, side by side in one run; plus
 * PyDy's evaluate followed by a dense LU solve in C, and the machine's scalar
 * throughput (independent multiply-add chains). Prints one JSON object.
 *
 * Built by bench/peers/c_core.sh with -DPC_N=3 (or 8) -DPOINT_H='"point_3.h"' against pydy_pc_N.c (PyDy's), the
 * test point point_N.h (bench/peers/pydy_peer.py) and libkanesim_cabi.a (generated/cabi).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define CAT3(a, b, c) a##b##c
#define XCAT3(a, b, c) CAT3(a, b, c)
#include POINT_H

#define NS N_SPEEDS
#define NX (2 * NS)

void evaluate(double input_0[N_PARAMS], double input_1[NS], double input_2[NS], double input_3[1],
              double output_0[NS * NS], double output_1[NS], double output_2[NS]);
void XCAT3(kanesim_pc, PC_N, _terms)(const double *x, const double *p, const double *inputs,
                                     double *qdot, double *mass, double *forcing);
int XCAT3(kanesim_pc, PC_N, _rhs)(const double *x, const double *p, const double *inputs, double *dx);
#define KS_TERMS XCAT3(kanesim_pc, PC_N, _terms)
#define KS_RHS XCAT3(kanesim_pc, PC_N, _rhs)

static double now_ns(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec * 1e9 + (double)t.tv_nsec;
}

/* Dense LU with partial pivoting, then the two triangular solves: a user's M \ f. */
static void lu_solve(double a[NS * NS], double b[NS]) {
    for (int k = 0; k < NS; k++) {
        int piv = k;
        for (int i = k + 1; i < NS; i++)
            if (fabs(a[i * NS + k]) > fabs(a[piv * NS + k])) piv = i;
        if (piv != k) {
            for (int j = 0; j < NS; j++) {
                double t = a[k * NS + j]; a[k * NS + j] = a[piv * NS + j]; a[piv * NS + j] = t;
            }
            double t = b[k]; b[k] = b[piv]; b[piv] = t;
        }
        for (int i = k + 1; i < NS; i++) {
            double l = a[i * NS + k] / a[k * NS + k];
            a[i * NS + k] = l;
            for (int j = k + 1; j < NS; j++) a[i * NS + j] -= l * a[k * NS + j];
            b[i] -= l * b[k];
        }
    }
    for (int i = NS - 1; i >= 0; i--) {
        double s = b[i];
        for (int j = i + 1; j < NS; j++) s -= a[i * NS + j] * b[j];
        b[i] = s / a[i * NS + i];
    }
}

/* State split the way PyDy's evaluate takes it. */
static double q_in[NS], u_in[NS];
static double pm[NS * NS], pqd[NS], pf[NS];
static double km[NS * NS], kqd[NS], kf[NS], kdx[NX];

static void pydy_terms(void) { evaluate((double *)POINT_P, q_in, u_in, (double *)POINT_F, pm, pqd, pf); }
static void pydy_rhs(void) {
    pydy_terms();
    lu_solve(pm, pf);
}
static void kanesim_terms(void) { KS_TERMS(POINT_X, POINT_P, POINT_F, kqd, km, kf); }
static void kanesim_rhs(void) { (void)KS_RHS(POINT_X, POINT_P, POINT_F, kdx); }

typedef void (*entry)(void);

/* ns per call of f over `calls` calls. */
static double time_once(entry f, long calls) {
    double t0 = now_ns();
    for (long i = 0; i < calls; i++) f();
    return (now_ns() - t0) / (double)calls;
}

static int cmp(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Scalar multiply-add throughput: 8 independent chains x = x * a + b (two operations per
 * step; built without contraction or vectorization), in operations per ns. */
static double scalar_ops_per_ns(long steps) {
    volatile double seed = 0.999999;
    double a = seed, b = 1e-7, x[8];
    for (int k = 0; k < 8; k++) x[k] = 1.0 + k * 1e-3;
    double t0 = now_ns();
    for (long i = 0; i < steps; i++)
        for (int k = 0; k < 8; k++) x[k] = x[k] * a + b;
    double dt = now_ns() - t0;
    double s = 0;
    for (int k = 0; k < 8; k++) s += x[k];
    if (s == 12345.0) printf("#");
    return 16.0 * (double)steps / dt;
}

static double maxdiff(const double *a, const double *b, int n) {
    double m = 0;
    for (int i = 0; i < n; i++) m = fmax(m, fabs(a[i] - b[i]));
    return m;
}

int main(int argc, char **argv) {
    int repeats = argc > 1 ? atoi(argv[1]) : 21;
    long calls = argc > 2 ? atol(argv[2]) : 200000;
    memcpy(q_in, POINT_X, sizeof q_in);
    memcpy(u_in, POINT_X + NS, sizeof u_in);

    /* The checks: the same M and f, and the same udot as the reference (sympy, 30 digits). */
    pydy_terms();
    kanesim_terms();
    double dm = maxdiff(pm, km, NS * NS), df = maxdiff(pf, kf, NS), dq = maxdiff(pqd, kqd, NS);
    pydy_rhs();
    int rc = KS_RHS(POINT_X, POINT_P, POINT_F, kdx);
    double du_pk = maxdiff(pf, kdx + NS, NS);
    double du_ref_p = maxdiff(pf, POINT_UDOT, NS), du_ref_k = maxdiff(kdx + NS, POINT_UDOT, NS);

    entry fs[4] = {pydy_terms, kanesim_terms, pydy_rhs, kanesim_rhs};
    double *t = malloc(sizeof(double) * 4 * (size_t)repeats);
    for (int k = 0; k < 4; k++) time_once(fs[k], calls / 10); /* warm-up */
    for (int r = 0; r < repeats; r++) /* interleaved, so that load changes hit all four */
        for (int k = 0; k < 4; k++) t[k * repeats + r] = time_once(fs[k], calls);
    double med[4];
    for (int k = 0; k < 4; k++) {
        qsort(t + k * repeats, (size_t)repeats, sizeof(double), cmp);
        med[k] = t[k * repeats + repeats / 2];
    }
    double thr[5];
    for (int r = 0; r < 5; r++) thr[r] = scalar_ops_per_ns(20000000);
    qsort(thr, 5, sizeof(double), cmp);

    printf("{\"n\": %d, \"speeds\": %d, \"repeats\": %d, \"calls_per_repeat\": %ld, ", PC_N, NS, repeats, calls);
    printf("\"pydy_c_terms_ns\": %.2f, \"kanesim_terms_ns\": %.2f, ", med[0], med[1]);
    printf("\"pydy_c_lu_rhs_ns\": %.2f, \"kanesim_rhs_ns\": %.2f, ", med[2], med[3]);
    printf("\"terms_ratio\": %.3f, \"rhs_ratio\": %.3f, ", med[0] / med[1], med[2] / med[3]);
    printf("\"max_diff_mass\": %.3g, \"max_diff_forcing\": %.3g, \"max_diff_qdot\": %.3g, ", dm, df, dq);
    printf("\"max_diff_udot_pydy_kanesim\": %.3g, \"max_diff_udot_pydy_ref\": %.3g, "
           "\"max_diff_udot_kanesim_ref\": %.3g, \"kanesim_rhs_rc\": %d, ",
           du_pk, du_ref_p, du_ref_k, rc);
    printf("\"scalar_ops_per_ns\": %.3f}\n", thr[2]);
    free(t);
    return (du_pk <= 1e-12 && du_ref_k <= 1e-12 && rc == 0) ? 0 : 1;
}

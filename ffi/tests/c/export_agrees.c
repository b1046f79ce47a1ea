/*
 * The C99 export of `pamkit export c` against the Rust evaluation (through the C ABI) at
 * 10,000 seeded random points inside the ranges: a law (states in [-1, 1]^n) and a pressure
 * table (scheduling variables over the grid, pressure deviation within +-2 bar). Fails when
 * any value differs by more than 1e-12 relative to max(|Rust value|, 1e-300).
 *
 *   export_agrees law.json table.json
 * compiled with the generated test_law.c and test_table.c.
 */
#include "pamkit.h"
#include "read_file.h"
#include "test_law.h"
#include "test_table.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define POINTS 10000
#define TOLERANCE 1e-12

static unsigned long long rng_state = 0x9E3779B97F4A7C15ull;

/* xorshift64*: a uniform double in [lo, hi]. */
static double uniform(double lo, double hi)
{
    unsigned long long x = rng_state;
    x ^= x >> 12;
    x ^= x << 25;
    x ^= x >> 27;
    rng_state = x;
    return lo + (hi - lo) * (double)((x * 2685821657736338717ull) >> 11) / 9007199254740992.0;
}

static double worst = 0.0;

static int agree(double c, double rust)
{
    const double rel = fabs(c - rust) / fmax(fabs(rust), 1e-300);
    worst = fmax(worst, rel);
    return rel <= TOLERANCE;
}

int main(int argc, char **argv)
{
    char err[512];
    char *text;
    PamkitLaw *law;
    PamkitTable *table;
    int i, j, bad = 0;

    if (argc < 3) {
        fprintf(stderr, "usage: %s law.json table.json\n", argv[0]);
        return 2;
    }
    if ((text = read_file(argv[1])) == NULL) {
        return 2;
    }
    law = pamkit_law_from_json(text, err, sizeof err);
    free(text);
    if ((text = read_file(argv[2])) == NULL) {
        return 2;
    }
    table = pamkit_table_from_json(text, err, sizeof err);
    free(text);
    if (law == NULL || table == NULL) {
        fprintf(stderr, "load: %s\n", err);
        return 1;
    }
    if (pamkit_law_nstates(law) != TEST_LAW_NSTATES || pamkit_law_ninputs(law) != TEST_LAW_NINPUTS) {
        fprintf(stderr, "the law's sizes differ from the generated header's\n");
        return 1;
    }
    for (i = 0; i < POINTS; ++i) {
        double x[TEST_LAW_NSTATES], u_c[TEST_LAW_NINPUTS], u_r[TEST_LAW_NINPUTS], v_r;
        for (j = 0; j < TEST_LAW_NSTATES; ++j) {
            x[j] = uniform(-1.0, 1.0);
        }
        test_law_control(x, u_c);
        if (pamkit_law_eval(law, x, TEST_LAW_NSTATES, u_r, TEST_LAW_NINPUTS, &v_r) !=
            PAMKIT_STATUS_OK) {
            return 1;
        }
        for (j = 0; j < TEST_LAW_NINPUTS; ++j) {
            bad += !agree(u_c[j], u_r[j]);
        }
        bad += !agree(test_law_value(x), v_r);
    }
    printf("law: %d points, worst relative difference %.3g\n", POINTS, worst);
    worst = 0.0;
    for (i = 0; i < POINTS; ++i) {
        const double s0 = uniform(TEST_TABLE_S0_MIN, TEST_TABLE_S0_MAX);
        const double s1 = uniform(TEST_TABLE_S1_MIN, TEST_TABLE_S1_MAX);
        const double p_pa = TEST_TABLE_EXPANSION_PA + uniform(-2e5, 2e5);
        const double xi[1] = {(p_pa - TEST_TABLE_EXPANSION_PA) / 1e5};
        double u_c[1], u_r[1], v_r;
        test_table_control(s0, s1, xi, u_c);
        if (pamkit_table_eval(table, s0, s1, xi, 1, u_r, 1, &v_r) != PAMKIT_STATUS_OK) {
            return 1;
        }
        bad += !agree(u_c[0], u_r[0]);
        bad += !agree(test_table_value(s0, s1, xi), v_r);
        /* The physical feedback R T mdot_FB, W, as PressureLoopTable::feedback_w. */
        bad += !agree(test_table_feedback_w(s0, s1, p_pa), u_r[0] * TEST_TABLE_INPUT_SCALE_W);
    }
    printf("table: %d points, worst relative difference %.3g\n", POINTS, worst);
    pamkit_law_free(law);
    pamkit_table_free(table);
    if (bad != 0) {
        fprintf(stderr, "FAIL: %d values beyond %g relative\n", bad, TOLERANCE);
        return 1;
    }
    return 0;
}

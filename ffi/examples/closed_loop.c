/*
 * The exported seed 001 cascade closed around the exported plant, in C: builds both from a
 * `pamkit export` file, runs the scenario at the exported sample time and prints the tracking
 * summary of `pamkit sim`. With a second argument (the summary JSON of
 * `pamkit sim --scenario seed001 --controller nmpc-hjb --summary FILE`) it compares the two
 * and fails beyond 1e-9 m (position) and 1e-9 bar (mean pressure).
 *
 *   closed_loop controller.json [pamkit-summary.json]
 */
#include "pamkit.h"
#include "read_file.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The number after "key": in a JSON text (NaN when absent). */
static double json_number(const char *text, const char *key)
{
    char quoted[128];
    const char *at;
    snprintf(quoted, sizeof quoted, "\"%s\"", key);
    at = strstr(text, quoted);
    if (at == NULL || (at = strchr(at + strlen(quoted), ':')) == NULL) {
        return NAN;
    }
    return strtod(at + 1, NULL);
}

int main(int argc, char **argv)
{
    char err[512];
    char *json;
    PamkitController *ctrl;
    PamkitPlant *plant;
    double m[4], x[4], u[2], r[2], dt, e, e_p;
    double max_x = 0.0, sum_x = 0.0, max_p = 0.0;
    long k, steps, fallbacks = 0, misses = 0, invalid = 0;
    int failed = 0;

    if (argc < 2) {
        fprintf(stderr, "usage: %s controller.json [pamkit-summary.json]\n", argv[0]);
        return 2;
    }
    json = read_file(argv[1]);
    if (json == NULL) {
        fprintf(stderr, "cannot read %s\n", argv[1]);
        return 2;
    }
    ctrl = pamkit_controller_new(json, err, sizeof err);
    if (ctrl == NULL) {
        fprintf(stderr, "controller: %s\n", err);
        return 1;
    }
    plant = pamkit_plant_new(json, err, sizeof err);
    free(json);
    if (plant == NULL) {
        fprintf(stderr, "plant: %s\n", err);
        return 1;
    }
    dt = pamkit_controller_sample_time_s(ctrl);
    steps = (long)floor(pamkit_controller_duration_s(ctrl) / dt + 0.5);
    /* As pamkit sim: the controller starts from the true rest state. */
    pamkit_plant_state(plant, x, 4);
    pamkit_controller_reset(ctrl, 0.0, x, 4);
    for (k = 0; k <= steps; ++k) {
        const double t = (double)k * dt;
        PamkitStatus s;
        pamkit_plant_measure(plant, m, 4);
        s = pamkit_controller_step(ctrl, t, m, 4, u, 2);
        if (s < 0) {
            fprintf(stderr, "step %ld: %s\n", k, pamkit_status_message(s));
            return 1;
        }
        fallbacks += s == PAMKIT_STATUS_FALLBACK;
        misses += s == PAMKIT_STATUS_DEADLINE_MISSED;
        invalid += s == PAMKIT_STATUS_INVALID_MEASUREMENT;
        pamkit_controller_reference(ctrl, t, r, 2);
        pamkit_plant_state(plant, x, 4);
        e = r[0] - x[0];
        e_p = (r[1] - 0.5 * (x[2] + x[3])) * 1e-5;
        max_x = fmax(max_x, fabs(e));
        sum_x += e * e;
        max_p = fmax(max_p, fabs(e_p));
        if (k == steps) {
            break;
        }
        if ((s = pamkit_plant_step(plant, u, 2)) != PAMKIT_STATUS_OK) {
            fprintf(stderr, "plant step %ld: %s\n", k, pamkit_status_message(s));
            return 1;
        }
    }
    printf("{\"samples\": %ld, \"position_max_abs_m\": %.17g, \"position_rms_m\": %.17g, "
           "\"mean_pressure_max_abs_bar\": %.17g, \"fallback_steps\": %ld, "
           "\"deadline_missed_steps\": %ld, \"invalid_measurement_steps\": %ld}\n",
           steps + 1, max_x, sqrt(sum_x / (double)(steps + 1)), max_p, fallbacks, misses,
           invalid);
    if (argc > 2) {
        const char *keys[3] = {"position_max_abs_m", "position_rms_m",
                               "mean_pressure_max_abs_bar"};
        const double ours[3] = {max_x, sqrt(sum_x / (double)(steps + 1)), max_p};
        char *expected = read_file(argv[2]);
        int i;
        if (expected == NULL) {
            fprintf(stderr, "cannot read %s\n", argv[2]);
            return 2;
        }
        for (i = 0; i < 3; ++i) {
            const double want = json_number(expected, keys[i]);
            const double diff = fabs(ours[i] - want);
            printf("%s: C %.17g, pamkit sim %.17g, |difference| %.3g\n", keys[i], ours[i], want,
                   diff);
            if (!(diff <= 1e-9)) {
                failed = 1;
            }
        }
        free(expected);
    }
    pamkit_plant_free(plant);
    pamkit_controller_free(ctrl);
    if (failed) {
        fprintf(stderr, "FAIL: the C loop differs from pamkit sim by more than 1e-9\n");
    }
    return failed;
}

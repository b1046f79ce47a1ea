/*
 * The C side of the step benchmark (ffi/tests/bench.sh): as step_bench.rs, through the C ABI
 * (pamkit_controller_step), timed with clock_gettime(CLOCK_MONOTONIC) around each call.
 *
 *   step_bench controller.json [SECONDS] [REPEATS]
 */
#define _POSIX_C_SOURCE 199309L
#include "pamkit.h"
#include "read_file.h"

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

int main(int argc, char **argv)
{
    char err[512];
    char *json;
    const double seconds = argc > 2 ? atof(argv[2]) : 10.0;
    const int repeats = argc > 3 ? atoi(argv[3]) : 5;
    double best = 1e300;
    int r;
    long steps = 0;
    if (argc < 2 || (json = read_file(argv[1])) == NULL) {
        fprintf(stderr, "usage: %s controller.json [SECONDS] [REPEATS]\n", argv[0]);
        return 2;
    }
    for (r = 0; r < repeats; ++r) {
        PamkitController *ctrl = pamkit_controller_new(json, err, sizeof err);
        PamkitPlant *plant = pamkit_plant_new(json, err, sizeof err);
        double x[4], m[4], u[2], total_s = 0.0, dt;
        long k;
        if (ctrl == NULL || plant == NULL) {
            fprintf(stderr, "%s\n", err);
            return 1;
        }
        dt = pamkit_controller_sample_time_s(ctrl);
        steps = (long)(seconds / dt + 0.5);
        pamkit_plant_state(plant, x, 4);
        pamkit_controller_reset(ctrl, 0.0, x, 4);
        for (k = 0; k < steps; ++k) {
            struct timespec a, b;
            pamkit_plant_measure(plant, m, 4);
            clock_gettime(CLOCK_MONOTONIC, &a);
            if (pamkit_controller_step(ctrl, (double)k * dt, m, 4, u, 2) < 0) {
                return 1;
            }
            clock_gettime(CLOCK_MONOTONIC, &b);
            total_s += (double)(b.tv_sec - a.tv_sec) + 1e-9 * (double)(b.tv_nsec - a.tv_nsec);
            if (pamkit_plant_step(plant, u, 2) != PAMKIT_STATUS_OK) {
                return 1;
            }
        }
        if (total_s / (double)steps * 1e6 < best) {
            best = total_s / (double)steps * 1e6;
        }
        pamkit_controller_free(ctrl);
        pamkit_plant_free(plant);
    }
    printf("c step: %.4f us (mean over the %ld steps of the first %g s, best of %d)\n", best, steps,
           seconds, repeats);
    free(json);
    return 0;
}

/*
 * Bad input through the C ABI returns the documented codes and messages, never a crash:
 * bad JSON, a wrong field, NULL and short error buffers, NULL handles and arrays, wrong
 * lengths, a NaN measurement, a NaN plant input.
 *
 *   bad_input controller.json
 */
#include "pamkit.h"
#include "read_file.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int failures = 0;

static void check(int ok, const char *what)
{
    printf("%s %s\n", ok ? "ok  " : "FAIL", what);
    failures += !ok;
}

int main(int argc, char **argv)
{
    char err[256], tiny[8], one[1];
    char *json;
    PamkitController *ctrl;
    PamkitPlant *plant;
    double m[4], u[2] = {-1.0, -1.0}, nan_m[4];
    const double nan_u[2] = {NAN, NAN};

    if (argc < 2 || (json = read_file(argv[1])) == NULL) {
        fprintf(stderr, "usage: %s controller.json\n", argv[0]);
        return 2;
    }

    /* Bad JSON: NULL handle, the CLI's message in err. */
    check(pamkit_controller_new("{\"format\": ", err, sizeof err) == NULL, "bad JSON: NULL");
    check(strncmp(err, "invalid parameter `json`: ", 26) == 0, "bad JSON: message names json");
    printf("     (%s)\n", err);
    check(pamkit_controller_new("{\"format\": \"other\"}", err, sizeof err) == NULL &&
              strstr(err, "missing field") != NULL,
          "missing fields: named");
    check(pamkit_plant_new("[1, 2]", err, sizeof err) == NULL && err[0] != '\0',
          "plant from bad JSON: NULL with a message");
    check(pamkit_law_from_json("{\"degree\": 0}", err, sizeof err) == NULL && err[0] != '\0',
          "law from bad JSON: NULL with a message");
    check(pamkit_table_from_json("{}", err, sizeof err) == NULL && err[0] != '\0',
          "table from bad JSON: NULL with a message");
    check(pamkit_controller_new(NULL, err, sizeof err) == NULL &&
              strstr(err, "NULL") != NULL,
          "NULL text: NULL, message says so");

    /* Error buffers: NULL, short (cut, NUL-terminated), one byte (empty string). */
    check(pamkit_controller_new("nonsense", NULL, 100) == NULL, "NULL err buffer: no crash");
    memset(tiny, 'x', sizeof tiny);
    check(pamkit_controller_new("nonsense", tiny, sizeof tiny) == NULL &&
              strlen(tiny) == sizeof tiny - 1,
          "short err buffer: cut and NUL-terminated");
    one[0] = 'x';
    check(pamkit_controller_new("nonsense", one, 1) == NULL && one[0] == '\0',
          "one-byte err buffer: empty string");

    /* A good file, then bad calls on good handles. */
    ctrl = pamkit_controller_new(json, err, sizeof err);
    plant = pamkit_plant_new(json, err, sizeof err);
    check(ctrl != NULL && plant != NULL && err[0] == '\0', "good file: handles, empty err");
    if (ctrl == NULL || plant == NULL) {
        return 1;
    }
    check(pamkit_controller_measurement_len(ctrl) == 4 && pamkit_controller_input_len(ctrl) == 2,
          "lengths 4 and 2");
    check(strcmp(pamkit_controller_measurement_name(ctrl, 2), "p_l_pa") == 0 &&
              strcmp(pamkit_controller_input_name(ctrl, 1), "u_r_v") == 0 &&
              pamkit_controller_measurement_name(ctrl, 4) == NULL,
          "names with units; NULL out of range");
    pamkit_plant_measure(plant, m, 4);
    check(pamkit_controller_step(ctrl, 0.0, m, 3, u, 2) == PAMKIT_STATUS_WRONG_LENGTH,
          "measurement_len 3: WRONG_LENGTH");
    check(pamkit_controller_step(ctrl, 0.0, m, 4, u, 3) == PAMKIT_STATUS_WRONG_LENGTH &&
              u[0] == -1.0,
          "input_len 3: WRONG_LENGTH, input untouched");
    check(pamkit_controller_step(ctrl, 0.0, NULL, 4, u, 2) == PAMKIT_STATUS_NULL_ARGUMENT,
          "NULL measurement: NULL_ARGUMENT");
    check(pamkit_controller_step(NULL, 0.0, m, 4, u, 2) == PAMKIT_STATUS_NULL_ARGUMENT,
          "NULL controller: NULL_ARGUMENT");
    memcpy(nan_m, m, sizeof m);
    nan_m[1] = NAN;
    check(pamkit_controller_step(ctrl, 0.0, nan_m, 4, u, 2) ==
                  PAMKIT_STATUS_INVALID_MEASUREMENT &&
              u[0] == 5.0 && u[1] == 5.0,
          "NaN measurement: INVALID_MEASUREMENT, valves neutral (5 V)");
    check(pamkit_controller_reset(ctrl, 0.0, nan_m, 4) == PAMKIT_STATUS_INVALID_MEASUREMENT,
          "reset from a NaN measurement: INVALID_MEASUREMENT");
    check(pamkit_controller_step(ctrl, 0.001, m, 4, u, 2) >= 0 && isfinite(u[0]) &&
              isfinite(u[1]),
          "the next finite measurement: finite inputs");
    check(pamkit_plant_step(plant, u, 1) == PAMKIT_STATUS_WRONG_LENGTH,
          "plant input_len 1: WRONG_LENGTH");
    check(pamkit_plant_step(plant, nan_u, 2) == PAMKIT_STATUS_DIVERGED,
          "NaN plant input: DIVERGED");
    check(pamkit_plant_time_s(plant) == 0.0 && pamkit_plant_measure(plant, m, 4) == 0 &&
              isfinite(m[0]),
          "after DIVERGED the plant keeps its last state");
    check(pamkit_plant_measure(NULL, m, 4) == PAMKIT_STATUS_NULL_ARGUMENT &&
              isnan(pamkit_plant_time_s(NULL)) && pamkit_controller_input_len(NULL) == 0,
          "NULL plant: NULL_ARGUMENT, NaN, 0");
    check(strcmp(pamkit_status_message(PAMKIT_STATUS_WRONG_LENGTH),
                 "an array length differs from the handle's") == 0,
          "status messages");
    pamkit_controller_free(ctrl);
    pamkit_plant_free(plant);
    pamkit_controller_free(NULL);
    pamkit_law_free(NULL);
    free(json);
    printf("%d failure(s)\n", failures);
    return failures != 0;
}

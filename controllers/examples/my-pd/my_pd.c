/* An example cotransport controller plug-in (docs/controllers.md): the
 * paper's PD law, u = -kd·v - kp·(x - x_d), plus an optional term that reads
 * the robot's own grip sensor and pushes against the load it puts into the
 * payload: u -= grip_gain · R_WB·F_grip. With grip_gain 0 (the default) it
 * computes exactly what "type": "pd" does.
 *
 * params (compact JSON, as the scenario's controller.params):
 *   {"kp": 0.5, "kd": 5, "grip_gain": 0.2}      kp, kd > 0; grip_gain >= 0 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cotransport_controller.h"

#define EXPORT __attribute__((visibility("default")))

typedef struct my_pd {
  double kp, kd, grip_gain;
} my_pd;

/* The number after "key": in compact JSON text; 0 when the key is absent,
 * -1 when its value is not a number. */
static int read_number(const char* json, const char* key, double* value) {
  char pattern[64];
  snprintf(pattern, sizeof pattern, "\"%s\":", key);
  const char* at = strstr(json, pattern);
  if (at == NULL) return 0;
  at += strlen(pattern);
  char* end = NULL;
  *value = strtod(at, &end);
  return end != at && isfinite(*value) ? 1 : -1;
}

static void* create(const char* params_json, char* error, unsigned long error_size) {
  my_pd pd = {0.0, 0.0, 0.0};
  if (read_number(params_json, "kp", &pd.kp) != 1 || !(pd.kp > 0.0)) {
    snprintf(error, error_size, "params.kp must be a number > 0 (params: %s)", params_json);
    return NULL;
  }
  if (read_number(params_json, "kd", &pd.kd) != 1 || !(pd.kd > 0.0)) {
    snprintf(error, error_size, "params.kd must be a number > 0 (params: %s)", params_json);
    return NULL;
  }
  if (read_number(params_json, "grip_gain", &pd.grip_gain) == -1 || !(pd.grip_gain >= 0.0)) {
    snprintf(error, error_size, "params.grip_gain must be a number >= 0 (params: %s)", params_json);
    return NULL;
  }
  my_pd* self = malloc(sizeof *self);
  if (self == NULL) {
    snprintf(error, error_size, "out of memory");
    return NULL;
  }
  *self = pd;
  return self;
}

/* v turned by the unit quaternion q = (w, x, y, z): q·v·q*. */
static void rotate(const double q[4], const double v[3], double out[3]) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  /* t = 2·(q_xyz × v); out = v + w·t + q_xyz × t */
  const double t[3] = {2.0 * (y * v[2] - z * v[1]), 2.0 * (z * v[0] - x * v[2]), 2.0 * (x * v[1] - y * v[0])};
  out[0] = v[0] + w * t[0] + (y * t[2] - z * t[1]);
  out[1] = v[1] + w * t[1] + (z * t[0] - x * t[2]);
  out[2] = v[2] + w * t[2] + (x * t[1] - y * t[0]);
}

static int compute(void* self, const cot_sensing* in, cot_command* out, char* error, unsigned long error_size) {
  const my_pd* pd = self;
  if (pd->grip_gain > 0.0 && !in->has_grip) {
    snprintf(error, error_size, "params.grip_gain needs the grip sensor: set robot.sensing.grip to true");
    return 1;
  }
  double grip_W[3] = {0.0, 0.0, 0.0};
  if (pd->grip_gain > 0.0) rotate(in->orientation, in->grip_force, grip_W);
  for (int k = 0; k < 3; ++k) {
    out->force[k] = -pd->kd * in->velocity[k] - pd->kp * (in->position[k] - in->target_position[k]);
    if (pd->grip_gain > 0.0) out->force[k] -= pd->grip_gain * grip_W[k];
    out->torque[k] = 0.0;
  }
  return 0;
}

static void destroy(void* self) { free(self); }

EXPORT const cot_controller_api* cot_controller_plugin(void) {
  static const cot_controller_api api = {COT_CONTROLLER_ABI_VERSION, "my-pd", create, compute, destroy};
  return &api;
}

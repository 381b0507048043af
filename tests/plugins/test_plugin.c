/* A plug-in for the tests: params {"mode": "..."} picks what it does wrong
 * (or right), so each failure the spec lists can be provoked on purpose.
 *   "zero"           force and torque 0
 *   "create-fails"   create returns NULL with a message
 *   "compute-fails"  compute returns 7 with a message from t >= 0.5 s
 *   "nan"            a NaN force from t >= 0.5 s
 *   "torque"         a torque of 0.01 N·m about z
 *   "one-per-robot"  fails when one instance is asked twice for one time
 *                    (an instance shared between robots would be)
 *   "push"           a force of params "newtons" along world x from the
 *                    robots whose first sensed x is below params "below_x"
 * and, for the tests of laws that fail past any message (a worker process
 * runs them), the paper's PD law (kp 0.5, kd 5, as "type": "pd" gives them)
 * until t >= 1 s, then:
 *   "pd"             nothing: the PD law to the end
 *   "segfault"       a write through a null pointer (SIGSEGV)
 *   "exit"           exit(0), as a law that "finishes" might
 *   "loop"           never returns
 *   "abort"          abort() (SIGABRT)
 *   "memory"         takes address space 64 MB at a time (touching a byte of
 *                    each: the limit is on address space, pages need not be
 *                    filled) and writes through the null pointer malloc
 *                    returns at the limit
 *   "segfault-when-told"  as "segfault" where the environment has
 *                    COTRANSPORT_TEST_PLUGIN_CRASH set, else "pd": a law
 *                    that fails on some runs only
 * Built three ways (tests/CMakeLists.txt): as is; with TEST_PLUGIN_ABI=2;
 * with TEST_PLUGIN_NO_EXPORT (no cot_controller_plugin symbol). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "controllers/cotransport_controller.h"

#ifndef TEST_PLUGIN_ABI
#define TEST_PLUGIN_ABI COT_CONTROLLER_ABI_VERSION
#endif

typedef struct instance {
  char mode[32];
  double last_time;
  double newtons, below_x;
  int pushes; /* -1 until the first compute */
} instance;

/* The number after "key": in the params, or `otherwise`. */
static double number_param(const char* params_json, const char* key, double otherwise) {
  char quoted[40];
  snprintf(quoted, sizeof quoted, "\"%s\":", key);
  const char* at = strstr(params_json, quoted);
  return at == NULL ? otherwise : strtod(at + strlen(quoted), NULL);
}

static void* create(const char* params_json, char* error, unsigned long error_size) {
  const char* at = strstr(params_json, "\"mode\":\"");
  if (at == NULL) {
    snprintf(error, error_size, "params need a mode");
    return NULL;
  }
  instance* self = calloc(1, sizeof *self);
  sscanf(at + 8, "%31[^\"]", self->mode);
  self->last_time = -1.0;
  self->newtons = number_param(params_json, "newtons", 0.0);
  self->below_x = number_param(params_json, "below_x", INFINITY);
  self->pushes = -1;
  if (strcmp(self->mode, "create-fails") == 0) {
    snprintf(error, error_size, "asked to fail in create");
    free(self);
    return NULL;
  }
  return self;
}

/* Whether `mode` is one of the PD law's: "pd" and those that fail from 1 s on. */
static int is_pd_mode(const char* mode) {
  static const char* const modes[] = {"pd", "segfault", "exit", "loop", "abort", "memory", "segfault-when-told"};
  for (size_t i = 0; i < sizeof modes / sizeof modes[0]; ++i)
    if (strcmp(mode, modes[i]) == 0) return 1;
  return 0;
}

static void misbehave(const char* mode) {
  if (strcmp(mode, "segfault") == 0 ||
      (strcmp(mode, "segfault-when-told") == 0 && getenv("COTRANSPORT_TEST_PLUGIN_CRASH"))) {
    volatile int* nowhere = NULL;
    *nowhere = 1;
  }
  if (strcmp(mode, "exit") == 0) exit(0);
  if (strcmp(mode, "loop") == 0)
    for (volatile unsigned long spin = 0;; ++spin) {
    }
  if (strcmp(mode, "abort") == 0) abort();
  if (strcmp(mode, "memory") == 0)
    for (;;) {
      const size_t block = (size_t)64 << 20;
      volatile char* taken = malloc(block);
      taken[0] = 1; /* NULL at the limit: a write through it */
    }
}

static int compute(void* opaque, const cot_sensing* in, cot_command* out, char* error, unsigned long error_size) {
  instance* self = opaque;
  memset(out, 0, sizeof *out);
  if (is_pd_mode(self->mode)) {
    if (in->time >= 1.0) misbehave(self->mode);
    for (int k = 0; k < 3; ++k)
      out->force[k] = -5.0 * in->velocity[k] - 0.5 * (in->position[k] - in->target_position[k]);
    return 0;
  }
  if (strcmp(self->mode, "compute-fails") == 0 && in->time >= 0.5) {
    snprintf(error, error_size, "asked to fail in compute");
    return 7;
  }
  if (strcmp(self->mode, "nan") == 0 && in->time >= 0.5) out->force[1] = NAN;
  if (strcmp(self->mode, "torque") == 0) out->torque[2] = 0.01;
  if (strcmp(self->mode, "push") == 0) {
    if (self->pushes < 0) self->pushes = in->position[0] < self->below_x;
    if (self->pushes) out->force[0] = self->newtons;
  }
  if (strcmp(self->mode, "one-per-robot") == 0) {
    if (in->time == self->last_time) {
      snprintf(error, error_size, "instance shared: asked twice at t = %g", in->time);
      return 1;
    }
    self->last_time = in->time;
  }
  return 0;
}

static void destroy(void* self) { free(self); }

#ifdef TEST_PLUGIN_NO_EXPORT
const cot_controller_api* not_the_plugin_entry(void);
const cot_controller_api* not_the_plugin_entry(void) {
#else
const cot_controller_api* cot_controller_plugin(void) {
#endif
  static const cot_controller_api api = {TEST_PLUGIN_ABI, "test", create, compute, destroy};
  return &api;
}

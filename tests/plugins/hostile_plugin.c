/* A plug-in for the tests of failing laws: the paper's PD law (kp 0.5,
 * kd 5, as "type": "pd" gives them) until t >= 1 s, then what params
 * {"mode": "..."} asks for:
 *   "pd"        nothing: the PD law to the end
 *   "segfault"  writes through a null pointer (SIGSEGV)
 *   "exit"      calls exit(0), as a law that "finishes" might
 *   "loop"      never returns
 *   "abort"     calls abort() (SIGABRT)
 *   "memory"    takes memory 64 MB at a time, touching every page, and
 *               writes through the null pointer malloc returns at the limit
 *   "error"     returns 5 with a message: a failure the law reports */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "controllers/cotransport_controller.h"

typedef struct instance {
  char mode[16];
} instance;

static void* create(const char* params_json, char* error, unsigned long error_size) {
  const char* at = strstr(params_json, "\"mode\":\"");
  if (at == NULL) {
    snprintf(error, error_size, "params need a mode");
    return NULL;
  }
  instance* self = calloc(1, sizeof *self);
  sscanf(at + 8, "%15[^\"]", self->mode);
  return self;
}

static void misbehave(const char* mode) {
  if (strcmp(mode, "segfault") == 0) {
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
      char* taken = malloc(block);
      memset(taken, 1, block); /* NULL at the limit: a write through it */
    }
}

static int compute(void* opaque, const cot_sensing* in, cot_command* out, char* error, unsigned long error_size) {
  const instance* self = opaque;
  if (in->time >= 1.0) {
    if (strcmp(self->mode, "error") == 0) {
      snprintf(error, error_size, "asked to fail at t = %g", in->time);
      return 5;
    }
    misbehave(self->mode);
  }
  for (int k = 0; k < 3; ++k) {
    out->force[k] = -5.0 * in->velocity[k] - 0.5 * (in->position[k] - in->target_position[k]);
    out->torque[k] = 0.0;
  }
  return 0;
}

static void destroy(void* self) { free(self); }

const cot_controller_api* cot_controller_plugin(void) {
  static const cot_controller_api api = {COT_CONTROLLER_ABI_VERSION, "hostile", create, compute, destroy};
  return &api;
}

/* cotransport's controller plug-in interface (docs/controllers.md).
 *
 * A plug-in is a shared library that exports one function,
 * cot_controller_plugin(), returning the table below. cotransport creates one
 * instance per robot and calls compute() at each of that robot's control
 * updates with what that robot alone senses of itself and the shared
 * reference: nothing of the payload, the other robots or their number.
 * C only, no other dependency, so a law can be written in C, C++ or anything
 * that makes a C shared library. Built-in laws go through the same table
 * layout inside the tool. */
#ifndef COTRANSPORT_CONTROLLER_H
#define COTRANSPORT_CONTROLLER_H

#ifdef __cplusplus
extern "C" {
#endif

/* The declarations exactly as docs/controllers.md gives them. */
/* clang-format off */
#define COT_CONTROLLER_ABI_VERSION 1
typedef struct cot_sensing {
  double time;
  double position[3], velocity[3];            /* own, sensed, world */
  double orientation[4];                      /* own R_WB as w, x, y, z */
  double angular_velocity[3];                 /* own, world */
  double initial_orientation[4];              /* own R_WB at t = 0, w, x, y, z */
  double target_position[3], target_velocity[3];
  double target_rotation[4];                  /* ΔR_d(t), w, x, y, z */
  double target_angular_velocity[3];          /* world */
  int has_grip;                               /* 1 with robot.sensing.grip */
  double grip_force[3], grip_torque[3];       /* own sensor, robot frame */
  int obstacle_count;                         /* obstacle points sensed, 0 to 8 */
  double obstacle_points[8][3];               /* nearest first, world */
} cot_sensing;
typedef struct cot_command { double force[3], torque[3]; } cot_command;  /* world */
typedef struct cot_controller_api {
  int abi_version;                            /* COT_CONTROLLER_ABI_VERSION */
  const char* name;
  void* (*create)(const char* params_json, char* error, unsigned long error_size);
  int (*compute)(void* self, const cot_sensing* in, cot_command* out,
                 char* error, unsigned long error_size);   /* 0: ok */
  void (*destroy)(void* self);
} cot_controller_api;
const cot_controller_api* cot_controller_plugin(void);   /* the one export */
/* clang-format on */

#ifdef __cplusplus
}
#endif

#endif /* COTRANSPORT_CONTROLLER_H */

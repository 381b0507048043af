/* The C interface of a cotransport controller plug-in (ABI 1): the one
 * header a plug-in needs (docs/controllers.md). */
#ifndef COTRANSPORT_CONTROLLER_H
#define COTRANSPORT_CONTROLLER_H

#ifdef __cplusplus
extern "C" {
#endif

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
  int obstacle_count;
  double obstacle_points[8][3];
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

#ifdef __cplusplus
}
#endif

#endif

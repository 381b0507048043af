#pragma once
// A trajectory's frame columns as numpy arrays, one per frames key of its
// file (docs/trajectory-format.md), with the same names and in the same
// order, present where the file has them.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "app/trajectory/trajectory.h"

namespace cot::python {

// Every column as a read-only array: float64 numbers ((F,), (F, 3), (F, 4)
// quaternions as x, y, z, w like the file, (F, N, 3) per robot), uint8 robot
// states and clip flags (F, N), lyapunov with NaN where the file has null,
// clearance_pair as int (F, 2) of [obstacle, part] with part -1 for the
// payload, and contacts and contacts_between as (F,) object arrays of lists
// of dicts, as the file writes each contact.
pybind11::dict frame_arrays(const Trajectory& trajectory);

// e_o(t), (F, 3): the payload's centre minus where it is steered at each frame.
pybind11::array error_array(const Trajectory& trajectory);

}  // namespace cot::python

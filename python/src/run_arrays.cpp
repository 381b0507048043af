#include "run_arrays.h"

#include <pybind11/numpy.h>

#include <cstdint>
#include <vector>

namespace py = pybind11;

namespace cot::python {

namespace {

template <class T>
py::array read_only(py::array_t<T> array) {
  py::detail::array_proxy(array.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return std::move(array);
}

py::array scalars(const std::vector<double>& column) {
  py::array_t<double> out(static_cast<py::ssize_t>(column.size()));
  std::copy(column.begin(), column.end(), out.mutable_data());
  return read_only(std::move(out));
}

py::array vectors(const std::vector<Vec3>& column) {
  py::array_t<double> out({static_cast<py::ssize_t>(column.size()), py::ssize_t{3}});
  double* d = out.mutable_data();
  for (const Vec3& v : column) d = std::copy(v.data(), v.data() + 3, d);
  return read_only(std::move(out));
}

py::array quaternions(const std::vector<Eigen::Quaterniond>& column) {
  py::array_t<double> out({static_cast<py::ssize_t>(column.size()), py::ssize_t{4}});
  double* d = out.mutable_data();
  // coeffs() is x, y, z, w: the file's order.
  for (const Eigen::Quaterniond& q : column) d = std::copy(q.coeffs().data(), q.coeffs().data() + 4, d);
  return read_only(std::move(out));
}

py::array robot_vectors(const std::vector<std::vector<Vec3>>& column, std::size_t robots) {
  py::array_t<double> out({static_cast<py::ssize_t>(column.size()), static_cast<py::ssize_t>(robots), py::ssize_t{3}});
  double* d = out.mutable_data();
  for (const auto& frame : column)
    for (const Vec3& v : frame) d = std::copy(v.data(), v.data() + 3, d);
  return read_only(std::move(out));
}

py::array robot_flags(const std::vector<std::vector<std::uint8_t>>& column, std::size_t robots) {
  py::array_t<std::uint8_t> out({static_cast<py::ssize_t>(column.size()), static_cast<py::ssize_t>(robots)});
  std::uint8_t* d = out.mutable_data();
  for (const auto& frame : column) d = std::copy(frame.begin(), frame.end(), d);
  return read_only(std::move(out));
}

py::array pairs(const std::vector<ClearancePair>& column) {
  py::array_t<int> out({static_cast<py::ssize_t>(column.size()), py::ssize_t{2}});
  int* d = out.mutable_data();
  for (const ClearancePair& p : column) {
    *d++ = p.obstacle;
    *d++ = p.part;
  }
  return read_only(std::move(out));
}

py::object part_name(int part) { return part == kPayloadPart ? py::object(py::str("payload")) : py::int_(part); }

py::list vector_list(const Vec3& v) { return py::make_tuple(v.x(), v.y(), v.z()).cast<py::list>(); }

// One list of contacts per frame (frames past the column's end have none).
py::array contact_lists(const std::vector<std::vector<ContactRecord>>& column, std::size_t frames) {
  py::array out(py::dtype("O"), std::vector<py::ssize_t>{static_cast<py::ssize_t>(frames)});
  for (std::size_t k = 0; k < frames; ++k) {
    py::list contacts;
    if (k < column.size())
      for (const ContactRecord& r : column[k]) {
        py::dict contact;
        contact["obstacle"] = r.obstacle;
        contact["part"] = part_name(r.part);
        contact["point"] = vector_list(r.point);
        contact["normal"] = vector_list(r.normal);
        contact["force"] = r.force;
        contacts.append(std::move(contact));
      }
    // Set one slot: numpy would make a list of equal-length lists a 2-D array.
    out.attr("__setitem__")(k, contacts);
  }
  py::detail::array_proxy(out.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return out;
}

}  // namespace

py::dict frame_arrays(const Trajectory& tr) {
  // The order and the conditions are the trajectory writer's (trajectory_json.cpp, write_frames).
  const std::size_t n = tr.robot_count();
  py::dict frames;
  frames["t"] = scalars(tr.t);
  frames["payload_position"] = vectors(tr.payload_position);
  frames["payload_orientation"] = quaternions(tr.payload_orientation);
  frames["payload_velocity"] = vectors(tr.payload_velocity);
  frames["payload_angular_velocity"] = vectors(tr.payload_angular_velocity);
  frames["robot_positions"] = robot_vectors(tr.robot_positions, n);
  frames["robot_forces"] = robot_vectors(tr.robot_forces, n);
  if (!tr.robot_states.empty()) {
    frames["robot_commanded_forces"] = robot_vectors(tr.robot_commanded_forces, n);
    frames["robot_states"] = robot_flags(tr.robot_states, n);
    frames["robot_clipped"] = robot_flags(tr.robot_clipped, n);
  }
  frames["lyapunov"] = scalars(tr.lyapunov);
  if (!tr.grip_forces.empty()) {
    frames["grip_forces"] = robot_vectors(tr.grip_forces, n);
    frames["grip_moments"] = robot_vectors(tr.grip_moments, n);
    frames["internal_force"] = scalars(tr.internal_force);
  }
  if (!tr.reference_position.empty()) frames["reference_position"] = vectors(tr.reference_position);
  if (!tr.reference_rotation.empty()) frames["reference_rotation"] = quaternions(tr.reference_rotation);
  if (!tr.robot_torques.empty()) frames["robot_torques"] = robot_vectors(tr.robot_torques, n);
  if (!tr.clearance.empty()) {
    frames["clearance"] = scalars(tr.clearance);
    frames["clearance_pair"] = pairs(tr.clearance_pair);
    frames["contacts"] = contact_lists(tr.contacts, tr.frame_count());
    frames["contacts_between"] = contact_lists(tr.contacts_between, tr.frame_count());
  }
  return frames;
}

py::array error_array(const Trajectory& tr) {
  std::vector<Vec3> error(tr.frame_count());
  for (std::size_t k = 0; k < error.size(); ++k) error[k] = tr.payload_position[k] - tr.reference_at(k);
  return vectors(error);
}

}  // namespace cot::python

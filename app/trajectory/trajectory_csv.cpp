#include "app/trajectory/trajectory_csv.h"

#include <cstdint>
#include <functional>
#include <optional>
#include <utility>

#include "app/common/csv.h"
#include "app/common/rotation.h"

namespace cot {

namespace {

using Row = std::vector<std::string>;

// A quantity's columns in one trajectory's export, and their fields at a frame.
struct Columns {
  std::vector<std::string> names;
  std::function<void(std::size_t frame, Row& row)> fields;
};

// A quantity of the export: its columns, or none where the trajectory did not
// record it (the robot effects' columns on a run without effects, loads in an
// older file).
using Quantity = std::function<std::optional<Columns>(const Trajectory&)>;

// "<name>_x_<unit>", "<name>_y_<unit>", "<name>_z_<unit>".
std::vector<std::string> axes(const std::string& name, const std::string& unit) {
  std::vector<std::string> names;
  for (const char* axis : {"x", "y", "z"}) names.push_back(name + "_" + axis + "_" + unit);
  return names;
}

// The fields of one entry of a column.
void number_fields(const double& x, Row& row) { row.push_back(csv_number(x)); }
void vec3_fields(const Vec3& v, Row& row) {
  for (int c = 0; c < 3; ++c) row.push_back(csv_number(v[c]));
}
void quaternion_fields(const Eigen::Quaterniond& q, Row& row) {
  for (const double c : {q.x(), q.y(), q.z(), q.w()}) row.push_back(csv_number(c));
}
void roll_pitch_yaw_fields(const Eigen::Quaterniond& q, Row& row) {
  vec3_fields(rpy_from_rotation(q.toRotationMatrix()), row);
}
void whole_fields(const std::uint8_t& x, Row& row) { row.push_back(std::to_string(x)); }
// A frame's contacts: how many points pushed, and their summed normal force.
void contact_fields(const std::vector<ContactRecord>& contacts, Row& row) {
  double total = 0.0;
  for (const auto& c : contacts) total += c.force;
  row.push_back(std::to_string(contacts.size()));
  row.push_back(csv_number(total));
}

// A quantity with one entry per frame in `member`, exported as `names`.
template <class Element>
Quantity per_frame(std::vector<Element> Trajectory::*member, std::vector<std::string> names,
                   void (*fields)(const Element&, Row&)) {
  return [=](const Trajectory& tr) -> std::optional<Columns> {
    const std::vector<Element>& column = tr.*member;
    if (column.size() != tr.frame_count()) return std::nullopt;
    return Columns{names, [&column, fields](std::size_t k, Row& row) { fields(column[k], row); }};
  };
}

// A quantity with one entry per robot and frame in `member`, exported as
// "robot<i>_<name>" for each of `names` and each robot i, 0-based as the
// scenario's robots[] and faults[].robot count them.
template <class Element>
Quantity per_robot(std::vector<std::vector<Element>> Trajectory::*member, std::vector<std::string> names,
                   void (*fields)(const Element&, Row&)) {
  return [=](const Trajectory& tr) -> std::optional<Columns> {
    const std::vector<std::vector<Element>>& column = tr.*member;
    if (column.size() != tr.frame_count()) return std::nullopt;
    Columns columns;
    for (std::size_t i = 0; i < tr.robot_count(); ++i)
      for (const std::string& name : names) columns.names.push_back("robot" + std::to_string(i) + "_" + name);
    columns.fields = [&column, fields](std::size_t k, Row& row) {
      for (const Element& entry : column[k]) fields(entry, row);
    };
    return columns;
  };
}

// Where the payload's centre is steered at each frame, x_d (r(t) of a moving
// target, else the target), and e_o = O − x_d, its error there.
Quantity steered_to() {
  return [](const Trajectory& tr) -> std::optional<Columns> {
    return Columns{axes("reference", "m"), [&tr](std::size_t k, Row& row) { vec3_fields(tr.reference_at(k), row); }};
  };
}
Quantity error_to_reference() {
  return [](const Trajectory& tr) -> std::optional<Columns> {
    return Columns{axes("error", "m"),
                   [&tr](std::size_t k, Row& row) { vec3_fields(tr.payload_position[k] - tr.reference_at(k), row); }};
  };
}

// Every quantity of the export, in column order (docs/csv-export.md). A new
// quantity is one line.
const std::vector<Quantity>& quantities() {
  static const std::vector<Quantity> list = {
      per_frame(&Trajectory::t, {"t_s"}, number_fields),
      per_frame(&Trajectory::payload_position, axes("payload_position", "m"), vec3_fields),
      steered_to(),
      error_to_reference(),
      per_frame(
          &Trajectory::payload_orientation,
          {"payload_orientation_qx", "payload_orientation_qy", "payload_orientation_qz", "payload_orientation_qw"},
          quaternion_fields),
      per_frame(&Trajectory::payload_orientation, {"payload_roll_rad", "payload_pitch_rad", "payload_yaw_rad"},
                roll_pitch_yaw_fields),
      per_frame(&Trajectory::payload_velocity, axes("payload_velocity", "m_per_s"), vec3_fields),
      per_frame(&Trajectory::payload_angular_velocity, axes("payload_angular_velocity_body", "rad_per_s"), vec3_fields),
      per_frame(&Trajectory::lyapunov, {"lyapunov_V_J"}, number_fields),
      per_robot(&Trajectory::robot_positions, axes("position", "m"), vec3_fields),
      per_robot(&Trajectory::robot_forces, axes("thrust", "N"), vec3_fields),
      per_robot(&Trajectory::robot_torques, axes("torque", "N_m"), vec3_fields),
      per_robot(&Trajectory::robot_commanded_forces, axes("commanded_thrust", "N"), vec3_fields),
      per_robot(&Trajectory::robot_states, {"state"}, whole_fields),
      per_robot(&Trajectory::robot_clipped, {"clipped"}, whole_fields),
      per_robot(&Trajectory::grip_forces, axes("grip_force", "N"), vec3_fields),
      per_robot(&Trajectory::grip_moments, axes("grip_moment", "N_m"), vec3_fields),
      per_frame(&Trajectory::internal_force, {"internal_force_N"}, number_fields),
      per_frame(&Trajectory::clearance, {"clearance_m"}, number_fields),
      per_frame(&Trajectory::contacts, {"contact_count", "contact_normal_force_N"}, contact_fields),
  };
  return list;
}

// The columns of the quantities `trajectory` holds.
std::vector<Columns> columns_of(const Trajectory& trajectory) {
  std::vector<Columns> columns;
  for (const Quantity& quantity : quantities())
    if (auto c = quantity(trajectory)) columns.push_back(std::move(*c));
  return columns;
}

std::vector<std::string> header_of(const std::vector<Columns>& columns) {
  std::vector<std::string> header;
  for (const Columns& c : columns) header.insert(header.end(), c.names.begin(), c.names.end());
  return header;
}

void write_rows(CsvWriter& writer, const std::vector<Columns>& columns, const Trajectory& trajectory) {
  Row row;
  row.reserve(writer.column_count());
  for (std::size_t k = 0; k < trajectory.frame_count(); ++k) {
    row.clear();
    for (const Columns& c : columns) c.fields(k, row);
    writer.row(row);
  }
}

}  // namespace

std::vector<std::string> trajectory_csv_header(const Trajectory& trajectory) {
  return header_of(columns_of(trajectory));
}

void write_trajectory_csv(std::ostream& out, const Trajectory& trajectory) {
  const std::vector<Columns> columns = columns_of(trajectory);
  CsvWriter writer(out, header_of(columns));
  write_rows(writer, columns, trajectory);
}

void write_trajectory_csv_file(const std::filesystem::path& target, const Trajectory& trajectory) {
  const std::vector<Columns> columns = columns_of(trajectory);
  write_csv_atomically(target, header_of(columns), [&](CsvWriter& writer) { write_rows(writer, columns, trajectory); });
}

}  // namespace cot

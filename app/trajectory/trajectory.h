#pragma once
// What a run produced: everything the renderer, the JSON exporter, the web
// viewer and the tests read. Nothing here refers to Bullet.

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "app/scenario/reference.h"

namespace cot {

using Vec3 = Eigen::Vector3d;

// One leaf of the payload's shape, posed in the payload frame P, for drawing.
struct PayloadPart {
  enum class Kind { kBox, kSphere, kCylinder, kMesh };
  Kind kind = Kind::kBox;
  Vec3 size = Vec3::Zero();    // box: full edge lengths
  double radius = 0.0;         // sphere, cylinder
  double length = 0.0;         // cylinder
  int axis = 2;                // cylinder: 0 = x, 1 = y, 2 = z
  std::vector<Vec3> vertices;  // mesh, scaled, in the part frame
  std::vector<std::array<int, 3>> triangles;
  Vec3 position = Vec3::Zero();                                     // part frame origin in P
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // part → P
};

// A static obstacle as built (docs/obstacles.md): its shape, posed in the
// WORLD (a mesh is its convex hull).
struct ObstacleGeometry {
  std::string name;
  PayloadPart shape;
};

// Which part of the body: the payload (any leaf), or robot i's cube.
inline constexpr int kPayloadPart = -1;

// One contact point in force during a frame's step, world frame.
struct ContactRecord {
  int obstacle = 0;            // index into TeamGeometry::obstacles
  int part = kPayloadPart;     // kPayloadPart or a robot index
  Vec3 point = Vec3::Zero();   // on the body
  Vec3 normal = Vec3::Zero();  // from the obstacle into the body
  double force = 0.0;          // normal force (N): the step's normal impulse / dt
};

// The body–obstacle pair nearest at a frame.
struct ClearancePair {
  int obstacle = 0;
  int part = kPayloadPart;
};

// The team as built: fixed for the whole run, all in the payload frame P
// (the obstacles in the world).
struct TeamGeometry {
  std::vector<PayloadPart> payload_parts;
  Vec3 payload_com = Vec3::Zero();    // O in P
  double robot_size = 0.0;            // cube edge
  std::vector<Vec3> robot_positions;  // robot centres in P
  std::vector<std::optional<Vec3>> robot_grips;
  // Robot frames B_i in P; identity unless the scenario turns them.
  std::vector<Eigen::Quaterniond> robot_orientations;
  std::optional<Vec3> thrust_limit;  // N per axis of each robot's own frame
  std::vector<ObstacleGeometry> obstacles;
};

// A moving target as the scenario gave it (docs/controllers.md): the shared
// reference r(t) through waypoints (the scenario's own Waypoint: time,
// world position and optional [roll, pitch, yaw] from the payload's
// attitude at t = 0).
struct Reference {
  std::string interpolation;  // "linear" or "step"
  std::vector<Waypoint> waypoints;
};

// ρ_o = Σ r_{i,o}: robots measured from the payload's centre of mass O, in P
// (a fact of the team's geometry, which the laws' predictions are made of).
Vec3 rho_o(const std::vector<Vec3>& robot_positions_P, const Vec3& payload_com_P);

// Thresholds of the settling rule, documented in docs/trajectory-format.md.
struct SettleRule {
  double speed = 1e-4;           // |v_O| at the last frame (m/s)
  double angular_speed = 1e-4;   // |ω| at the last frame (rad/s)
  double centroid_error = 1e-4;  // |mean x_i − x_d| at the last frame (m)
  double position_band = 1e-3;   // settling band around the final position of O (m)
  double angle_band = 1e-3;      // settling band around the final orientation (rad)
};

// What a robot's thrusters do; frames store it as this integer.
enum class RobotState : std::uint8_t { kActive = 0, kOff = 1, kStuck = 2 };

// Robot effects over a run (docs/trajectory-format.md, `summary.effects`);
// present only when the scenario has an effect in force.
struct RobotThrust {
  Vec3 peak_force = Vec3::Zero();  // largest |f| per axis of the robot's own frame (N)
  double clipped_share = 0.0;      // share of its active control updates the limit clipped
  double impulse = 0.0;            // ∫|f| dt over the run (N·s)
};

// The robot and axis of its own frame that the thrust limit clipped most
// often, and for how long: the share alone depends on the run's length.
struct MostClipped {
  std::size_t robot = 0;
  int axis = 0;          // 0 = x, 1 = y, 2 = z
  double share = 0.0;    // of the robot's active control updates
  double seconds = 0.0;  // those updates times the control period
};

struct FaultEvent {
  std::size_t robot = 0;
  std::string mode;                // "off" or "stuck"
  double time = 0.0;               // as the scenario asked
  std::optional<double> acted_at;  // the control update it took effect at; empty if after the run
};

// Statistics of e_o over the final window: the last kNoiseWindowShare of the
// run's time (docs/trajectory-format.md).
struct NoiseStatistics {
  double window_start = 0.0;
  double window_end = 0.0;
  Vec3 error_mean = Vec3::Zero();
  double error_mean_norm = 0.0;   // |mean e_o|
  Vec3 error_std = Vec3::Zero();  // per axis
  // σ of |e_o| over the window; empty in files written before it existed.
  std::optional<double> error_norm_std;
};

struct EffectsSummary {
  // Names of the effects in force: "robot_inertia", "thrust_limit",
  // "control_rate", "sensing_delay", "sensing_noise", "faults".
  std::vector<std::string> in_force;
  // Which prediction summary.predicted_error is, or why there is none.
  std::string prediction;
  std::vector<FaultEvent> faults;
  std::vector<RobotThrust> robots;
  // Per axis of the robot frame, the largest share over the robots of their
  // active control updates that the limit clipped on that axis; empty in
  // files written before it existed.
  std::optional<Vec3> axis_clipped_share;
  // With a thrust limit that clipped at all; empty in files written before it existed.
  std::optional<MostClipped> most_clipped;
  std::optional<NoiseStatistics> noise;
};

// Grip loads over a run (docs/trajectory-format.md `summary.loads`,
// docs/loads.md): per robot its peaks, its final grip force and the
// steady-state prediction.
struct RobotLoads {
  double peak_grip_force = 0.0;  // max over frames of |F_i| (N)
  double peak_grip_force_time = 0.0;
  double peak_grip_moment = 0.0;  // max over frames of |M_i| (N·m)
  double peak_grip_moment_time = 0.0;
  Vec3 final_grip_force = Vec3::Zero();  // F_i at the last frame, world
  // −kp·R_final·(p_i − p̄_A), world (zero for an `off` robot); empty where
  // nothing is predicted, as is the tolerance the check holds F_i to (N).
  std::optional<Vec3> predicted_grip_force;
  std::optional<double> steady_state_tolerance;
  double internal_share = 0.0;  // |F_int,i|² / ‖F_int‖² at the peak-internal-force frame
};

struct LoadsSummary {
  std::vector<Vec3> grip_points;                // g_i in P
  std::vector<std::string> grip_point_sources;  // "scenario" or "nearest surface point"
  int grasp_rank = 0;                           // rank of the 6×3N grasp matrix
  std::string grasp_case;                       // "full rank" or "degenerate: …"
  std::vector<RobotLoads> robots;
  double peak_internal_force = 0.0;  // max over frames of ‖F_int‖ (N)
  double peak_internal_force_time = 0.0;
  double final_internal_force = 0.0;
  // The steady-state prediction used, or "none: …" and why.
  std::string steady_state;
};

// One contact episode of a body part on an obstacle: its touches (steps that
// pushed) less than kContactEpisodeGap apart. Its mean force does not grow as
// the time step shrinks, as the largest one step's force does.
struct ContactEpisode {
  ClearancePair pair;
  double start = 0.0;       // s, the start of its first step
  double duration = 0.0;    // s, from that start to the end of its last step
  double impulse = 0.0;     // N·s, Σ of its normal impulses
  double mean_force = 0.0;  // N, impulse / duration
};

// Touches of a pair closer than this (s) are one episode: a body pressed
// on an obstacle leaves and touches it again step after step.
inline constexpr double kContactEpisodeGap = 0.1;
// The episodes a summary lists, those of the largest impulse.
inline constexpr std::size_t kListedContactEpisodes = 10;

// Obstacles over a run (docs/obstacles.md, "What a run records"). Contact
// counts, the peak force and the impulse are over every physics step, not
// only the recorded frames.
struct ObstaclesSummary {
  double min_clearance = 0.0;  // m, 0 if the body touched
  double min_clearance_time = 0.0;
  ClearancePair min_clearance_pair;
  std::optional<double> first_contact_time;  // s, the start of the step it pushed in
  std::optional<ClearancePair> first_contact_pair;
  long long contact_events = 0;  // a pair (obstacle, part) touching after not touching
  // N, the largest sum of normal forces over one step: an impact's impulse
  // over one step's length, so it grows as the time step shrinks.
  double peak_normal_force = 0.0;
  double peak_normal_force_time = 0.0;
  double contact_impulse = 0.0;  // N·s, Σ over steps of the normal impulses
  long long contact_episodes = 0;
  // The kListedContactEpisodes episodes of the largest impulse, in time
  // order; empty in files written before episodes existed.
  std::vector<ContactEpisode> episodes;
  bool ends_in_contact = false;  // the last step pushed
  std::string outcome;           // "reached", "blocked" or "moving"
};

// A moving target (a reference whose r(t) moves): e_o to r(t) while it
// moves, and the robots' centroid's lag behind it.
struct TrackingSummary {
  double moving_time = 0.0;  // s of the run during which r(t) moves
  double error_mean = 0.0;   // mean |e_o| over the frames while r(t) moves (m)
  double error_max = 0.0;    // largest of those (m)
  double error_max_time = 0.0;
  // −(x̄ − r)·v̂ at the last frame while r(t) moves, v its velocity then (m).
  double lag = 0.0;
  double lag_time = 0.0;
  double speed = 0.0;                   // |v| then (m/s)
  std::optional<double> predicted_lag;  // the law's theory: kd·|v|/kp for pd, 0 for pd-tracking
};

// A reference attitude (a waypoint with a rotation): the payload's attitude
// at the last frame against ΔR_d(t)·R_WP(0).
struct AttitudeSummary {
  double final_error = 0.0;                     // rad, the angle between the two
  std::optional<double> predicted_final_error;  // the law's theory: 0 for pd-attitude
};

struct Summary {
  Vec3 final_error = Vec3::Zero();  // e_o = x_o - x_d at the last frame
  double final_error_norm = 0.0;
  // Whether the theory predicts the final error. Without robot effects it
  // always does; with a stuck robot, or every robot off, it does not.
  bool has_prediction = true;
  Vec3 predicted_error = Vec3::Zero();    // e_o* = -(1/N) R_final ρ_o (active robots only after `off` faults)
  double predicted_error_norm = 0.0;      // |ρ_o| / N (likewise)
  Vec3 rho_o = Vec3::Zero();              // Σ r_{i,o}, payload frame
  Vec3 final_orientation = Vec3::Zero();  // roll, pitch, yaw
  bool settled = false;
  std::optional<double> settling_time;  // s; empty when not settled
  SettleRule settle_rule;               // the thresholds that decided `settled`
  std::vector<std::string> warnings;
  // One stable short code per warning, in the same order (app/theory/law_theory.h
  // lists them); empty in files written before codes existed.
  std::vector<std::string> warning_codes;
  long long steps = 0;  // physics steps taken
  std::optional<EffectsSummary> effects;
  // Set for every new run; absent in files written before loads existed.
  std::optional<LoadsSummary> loads;
  // Only for runs with obstacles.
  std::optional<ObstaclesSummary> obstacles;
  // Only for runs whose reference moves, and for those with a reference attitude.
  std::optional<TrackingSummary> tracking;
  std::optional<AttitudeSummary> attitude;
};

// Samples, column-wise; frame k of every column belongs to time t[k].
struct Trajectory {
  std::string name;
  std::string title;
  Vec3 target = Vec3::Zero();  // with a reference: its last waypoint's position
  std::optional<Reference> reference;
  // The scenario's `safety.clearance` (m), where it has a safety stage: what
  // the clearance plot draws as a line.
  std::optional<double> safety_clearance;
  TeamGeometry geometry;

  std::vector<double> t;
  std::vector<Vec3> payload_position;                   // O, world
  std::vector<Eigen::Quaterniond> payload_orientation;  // P → world
  std::vector<Vec3> payload_velocity;                   // of O, world
  std::vector<Vec3> payload_angular_velocity;           // payload frame
  std::vector<std::vector<Vec3>> robot_positions;       // [frame][robot], world
  std::vector<std::vector<Vec3>> robot_forces;          // [frame][robot], world, as applied
  std::vector<double> lyapunov;                         // V, Eq. (16)
  // With robot effects only (empty otherwise): what each controller asked for
  // (world), each robot's RobotState as an integer, and whether the thrust it
  // held at that frame was clipped.
  std::vector<std::vector<Vec3>> robot_commanded_forces;
  std::vector<std::vector<std::uint8_t>> robot_states;
  std::vector<std::vector<std::uint8_t>> robot_clipped;
  // Grip loads (docs/loads.md), world: the force F_i each robot pushes into
  // the payload and the moment M_i about its grip point, and ‖F_int‖.
  std::vector<std::vector<Vec3>> grip_forces;
  std::vector<std::vector<Vec3>> grip_moments;
  std::vector<double> internal_force;
  // With a reference only: r(t), world; and ΔR_d(t) where a waypoint has a rotation.
  std::vector<Vec3> reference_position;
  std::vector<Eigen::Quaterniond> reference_rotation;
  // With `robot.actuation: "wrench"` only: the torque each robot applied, world (N·m).
  std::vector<std::vector<Vec3>> robot_torques;
  // With obstacles only (empty otherwise): the least body–obstacle distance
  // (0 in contact) and its pair, and the contacts in force during the step
  // that follows the frame (none after the last): those its loads include.
  std::vector<double> clearance;
  std::vector<ClearancePair> clearance_pair;
  std::vector<std::vector<ContactRecord>> contacts;
  // With obstacles only: where a frame's own step had no contacts, those of
  // the first later step before the next frame that had any (an impact
  // shorter than the frames' spacing); else none. A file written before it
  // existed reads as none.
  std::vector<std::vector<ContactRecord>> contacts_between;

  Summary summary;

  // The contacts frame k shows (the video, the viewer): its own or, where it
  // has none, those between it and the next frame. Empty without obstacles.
  const std::vector<ContactRecord>& shown_contacts(std::size_t k) const {
    static const std::vector<ContactRecord> none;
    if (k >= contacts.size()) return none;
    return contacts[k].empty() && k < contacts_between.size() ? contacts_between[k] : contacts[k];
  }

  std::size_t frame_count() const { return t.size(); }
  std::size_t robot_count() const { return geometry.robot_positions.size(); }
  // Pose of the payload frame P in the world at frame k.
  Eigen::Isometry3d payload_pose(std::size_t k) const;
  // Where the payload's centre is steered at frame k, x_d: r(t) of a moving
  // target, else the target. e_o at frame k is payload_position[k] minus it.
  const Vec3& reference_at(std::size_t k) const { return reference_position.empty() ? target : reference_position[k]; }
};

}  // namespace cot

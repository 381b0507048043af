// The measure registry (app/trajectory/measures.h): what each table reads of
// it, the docs' table of it, and the measures a run's frames give.

#include "app/trajectory/measures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "app/analysis/regression.h"
#include "app/scenario/mass_properties.h"
#include "app/scenario/scenario_file.h"
#include "app/simulation/obstacle_record.h"
#include "app/simulation/simulate.h"
#include "app/trajectory/trajectory_json.h"
#include "app/trajectory/trajectory_reader.h"
#include "docs_table.h"
#include "test_support.h"

namespace cot {
namespace {

namespace fs = std::filesystem;

// results.csv's columns as docs/campaign-format.md's table lists them.
std::vector<std::string> documented_columns() {
  return test::docs_table_names("campaign-format.md", "## results.csv", "| column | meaning |");
}

TEST(MeasuresTest, DocsTableListsEveryMeasureInOrder) {
  std::vector<std::string> registered;
  for (const Measure& m : measures()) registered.push_back(m.name);
  // results.csv ends with the campaign's own column, after every figure.
  registered.push_back("failure");
  EXPECT_EQ(documented_columns(), registered);
}

TEST(MeasuresTest, NamesAreUniqueAndEveryEntryIsDescribed) {
  std::set<std::string> seen;
  for (const Measure& m : measures()) {
    EXPECT_TRUE(seen.insert(m.name).second) << m.name;
    EXPECT_STRNE(m.description, "") << m.name;
  }
}

TEST(MeasuresTest, FieldsAndJsonSayNoneAsEmptyAndNull) {
  EXPECT_EQ(measure_field(MeasureValue()), "");
  EXPECT_EQ(measure_json(MeasureValue()), nullptr);
  EXPECT_EQ(measure_field(MeasureValue(0.1)), "0.1");
  EXPECT_EQ(measure_field(MeasureValue(12LL)), "12");
  EXPECT_EQ(measure_field(MeasureValue(true)), "1");
  EXPECT_EQ(measure_field(MeasureValue(false)), "0");
  EXPECT_EQ(measure_json(MeasureValue(false)), false);
  EXPECT_EQ(measure_field(MeasureValue(std::string("a;b"))), "a;b");
}

Trajectory run_shipped(const std::string& name) {
  const Scenario scenario = load_scenario(test::scenarios_dir() / (name + ".json"));
  return simulate(scenario, compute_mass_properties(scenario));
}

// The value of the measure `name` for `tr`, as a number (NaN for none).
double measured(const Trajectory& tr, const std::string& name) {
  for (const Measure& m : measures())
    if (name == m.name) {
      const MeasureValue value = m.value(tr);
      if (const double* x = std::get_if<double>(&value)) return *x;
      if (const long long* n = std::get_if<long long>(&value)) return static_cast<double>(*n);
      return std::nan("");
    }
  ADD_FAILURE() << "no measure " << name;
  return std::nan("");
}

// The tracking figures recomputed from the recorded r(t) alone: the frames
// whose r(t) moves on to the next frame's, the lag along that step.
struct FrameTracking {
  double mean = 0.0, max = 0.0, lag = 0.0;
};
FrameTracking tracking_from_frames(const Trajectory& tr) {
  FrameTracking out;
  std::size_t moving = 0;
  for (std::size_t k = 0; k + 1 < tr.frame_count(); ++k) {
    const Vec3 step = tr.reference_position[k + 1] - tr.reference_position[k];
    if (step.norm() == 0.0) continue;
    const double e = (tr.payload_position[k] - tr.reference_position[k]).norm();
    out.mean += e;
    out.max = std::max(out.max, e);
    ++moving;
    Vec3 sum = Vec3::Zero();
    for (const Vec3& p : tr.robot_positions[k]) sum += p;
    out.lag = (tr.reference_position[k] - sum / static_cast<double>(tr.robot_count())).dot(step.normalized());
  }
  out.mean /= static_cast<double>(moving);
  return out;
}

// waypoint-tour-pd: 2 m per minute on three legs, kd/kp = 10 s. The figures
// equal the frames' (1e-9 m: the same numbers summed in the same order, the
// direction from r(t)'s steps rather than its waypoints), and the lag at the
// end of the last leg is the theory's kd·v/kp within 1e-3 m (what is left of
// the turn at t = 120 s after 60 s; the run gives about 2e-5 m).
TEST(MeasuresTest, TrackingIsTheFramesErrorWhileTheReferenceMovesAndPdLagsByKdVOverKp) {
  const Trajectory tr = run_shipped("waypoint-tour-pd");
  ASSERT_TRUE(tr.summary.tracking);
  const TrackingSummary& t = *tr.summary.tracking;
  const FrameTracking frames = tracking_from_frames(tr);
  EXPECT_NEAR(t.error_mean, frames.mean, 1e-9);
  EXPECT_NEAR(t.error_max, frames.max, 1e-9);
  EXPECT_NEAR(t.lag, frames.lag, 1e-9);
  EXPECT_DOUBLE_EQ(t.moving_time, 180.0);
  EXPECT_NEAR(t.speed, 2.0 / 60.0, 1e-12);
  ASSERT_TRUE(t.predicted_lag);
  EXPECT_NEAR(*t.predicted_lag, 10.0 * 2.0 / 60.0, 1e-12);
  EXPECT_NEAR(t.lag, *t.predicted_lag, 1e-3);
  EXPECT_DOUBLE_EQ(measured(tr, "tracking_lag"), t.lag);
  EXPECT_DOUBLE_EQ(measured(tr, "predicted_tracking_lag"), *t.predicted_lag);
  EXPECT_DOUBLE_EQ(measured(tr, "tracking_error_mean"), t.error_mean);
}

// pd-tracking feeds r(t)'s velocity forward: its theory's lag is 0, and the
// run's is within 1e-3 m of it.
TEST(MeasuresTest, PdTrackingHasNoLag) {
  const Trajectory tr = run_shipped("waypoint-tour-pd-tracking");
  ASSERT_TRUE(tr.summary.tracking);
  ASSERT_TRUE(tr.summary.tracking->predicted_lag);
  EXPECT_EQ(*tr.summary.tracking->predicted_lag, 0.0);
  EXPECT_NEAR(tr.summary.tracking->lag, 0.0, 1e-3);
}

TEST(MeasuresTest, AFixedTargetHasNoTrackingOrAttitudeFigures) {
  const Trajectory tr = run_shipped("paper-2-box-4-asymmetric");
  EXPECT_FALSE(tr.summary.tracking);
  EXPECT_FALSE(tr.summary.attitude);
  EXPECT_TRUE(std::isnan(measured(tr, "tracking_lag")));
  EXPECT_TRUE(std::isnan(measured(tr, "final_attitude_error")));
}

// The angle from the matrices' trace, not the quaternions the analysis
// uses: equal within 1e-7 rad (acos near 1 loses half the digits).
TEST(MeasuresTest, AttitudeErrorIsTheAngleToTheReferenceAttitudeAndVerifyHoldsItToTheTheory) {
  const Trajectory tr = run_shipped("attitude-2-box-turn");
  ASSERT_TRUE(tr.summary.attitude);
  const std::size_t last = tr.frame_count() - 1;
  const Eigen::Matrix3d wanted = (tr.reference_rotation[last] * tr.payload_orientation[0]).toRotationMatrix();
  const Eigen::Matrix3d R = tr.payload_orientation[last].toRotationMatrix();
  const double angle = std::acos(std::clamp(((R.transpose() * wanted).trace() - 1.0) / 2.0, -1.0, 1.0));
  EXPECT_NEAR(tr.summary.attitude->final_error, angle, 1e-7);
  EXPECT_GT(angle, 1e-5);  // the residual the issue found by hand, about 1.4e-4 rad
  ASSERT_TRUE(tr.summary.attitude->predicted_final_error);
  EXPECT_EQ(*tr.summary.attitude->predicted_final_error, 0.0);

  const auto check = [](const Trajectory& run) {
    for (const Check& c : check_run(run, std::nullopt))
      if (c.name == "theory.attitude") return std::optional<bool>(c.passed);
    return std::optional<bool>();
  };
  ASSERT_EQ(check(tr), true);
  // Either side of the tolerance, the settle rule's angle band.
  Trajectory off = tr;
  off.summary.attitude->final_error = tr.summary.settle_rule.angle_band * 1.01;
  EXPECT_EQ(check(off), false);
  off.summary.attitude->final_error = tr.summary.settle_rule.angle_band * 0.99;
  EXPECT_EQ(check(off), true);
  off.summary.settled = false;
  EXPECT_EQ(check(off), false);
  // No theory, no check.
  off.summary.attitude->predicted_final_error.reset();
  EXPECT_FALSE(check(off));
}

// The squeeze at the end of the run, not only at its peak: the last frame's.
TEST(MeasuresTest, FinalSqueezeIsTheLastFramesInternalAndGripForces) {
  const Trajectory tr = run_shipped("paper-2-box-4-asymmetric");
  double largest = 0.0;
  for (const Vec3& f : tr.grip_forces.back()) largest = std::max(largest, f.norm());
  EXPECT_DOUBLE_EQ(measured(tr, "final_internal_force"), tr.internal_force.back());
  EXPECT_DOUBLE_EQ(measured(tr, "max_final_grip_force"), largest);
  EXPECT_LT(measured(tr, "final_internal_force"), measured(tr, "peak_internal_force") + 1e-12);
}

// astrobee-2-box-4-limits: the robot and axis clipped most, recomputed from
// the frames' commanded thrusts in each robot's frame against the limit.
// Frames sample every control update's thrust at 30 Hz only, so the share
// agrees within 0.01 and the time within 1 s (the run clips for about 6 s).
TEST(MeasuresTest, MostClippedRobotAndAxisAreTheFramesAndTheTimeIsInSeconds) {
  const Trajectory tr = run_shipped("astrobee-2-box-4-limits");
  ASSERT_TRUE(tr.summary.effects && tr.summary.effects->most_clipped);
  const MostClipped& most = *tr.summary.effects->most_clipped;
  const Vec3 limit = *tr.geometry.thrust_limit;
  std::size_t best_robot = 0;
  int best_axis = 0;
  double best = -1.0;
  const double spacing = tr.t[1] - tr.t[0];
  for (std::size_t i = 0; i < tr.robot_count(); ++i)
    for (int a = 0; a < 3; ++a) {
      double clipped = 0.0;
      for (std::size_t k = 0; k < tr.frame_count(); ++k) {
        const Eigen::Matrix3d R_WB =
            tr.payload_orientation[k].toRotationMatrix() * tr.geometry.robot_orientations[i].toRotationMatrix();
        const Vec3 f_B = R_WB.transpose() * tr.robot_commanded_forces[k][i];
        if (std::abs(f_B[a]) > limit[a] * (1.0 + 1e-9)) clipped += 1.0;
      }
      if (clipped > best) {
        best = clipped;
        best_robot = i;
        best_axis = a;
      }
    }
  EXPECT_EQ(most.robot, best_robot);
  EXPECT_EQ(most.axis, best_axis);
  EXPECT_NEAR(most.share, best / static_cast<double>(tr.frame_count()), 0.01);
  EXPECT_NEAR(most.seconds, best * spacing, 1.0);
  EXPECT_GT(most.seconds, 1.0);
  EXPECT_DOUBLE_EQ(measured(tr, "most_clipped_time"), most.seconds);
  EXPECT_DOUBLE_EQ(measured(tr, "most_clipped_robot"), static_cast<double>(most.robot));
}

physics::Contact touch(double impulse) {
  physics::Contact c;
  c.normal_impulse = impulse;
  return c;
}

// Episodes join touches of one pair less than kContactEpisodeGap apart:
// either side of the gap, exactly (the steps are chosen so).
TEST(MeasuresTest, ContactEpisodesJoinTouchesCloserThanTheGap) {
  const double dt = 0.01;
  for (const double gap : {kContactEpisodeGap - dt, kContactEpisodeGap + dt}) {
    ObstacleRecord record(1);
    record.step(1.0, dt, {touch(0.5)});
    record.step(1.0 + dt, dt, {touch(0.25)});
    record.step(1.0 + 2 * dt, dt, {});  // then none until the gap is over
    record.step(1.0 + 2 * dt + gap, dt, {touch(0.25)});
    const ObstaclesSummary s = record.summary();
    const bool joined = gap < kContactEpisodeGap;
    ASSERT_EQ(s.contact_episodes, joined ? 1 : 2) << gap;
    ASSERT_EQ(s.episodes.size(), joined ? 1u : 2u);
    const ContactEpisode& first = s.episodes.front();
    EXPECT_DOUBLE_EQ(first.start, 1.0);
    EXPECT_NEAR(first.duration, joined ? 3 * dt + gap : 2 * dt, 1e-12);
    EXPECT_DOUBLE_EQ(first.impulse, joined ? 1.0 : 0.75);
    EXPECT_NEAR(first.mean_force, first.impulse / first.duration, 1e-9);
    EXPECT_EQ(s.contact_events, 2);  // the per-step count is unchanged
  }
}

TEST(MeasuresTest, OnlyTheLargestEpisodesAreListedInTimeOrder) {
  ObstacleRecord record(1);
  for (std::size_t k = 0; k < kListedContactEpisodes + 2; ++k)
    record.step(static_cast<double>(k), 0.01, {touch(k == 0 ? 0.001 : 1.0 + static_cast<double>(k))});
  const ObstaclesSummary s = record.summary();
  EXPECT_EQ(s.contact_episodes, static_cast<long long>(kListedContactEpisodes + 2));
  ASSERT_EQ(s.episodes.size(), kListedContactEpisodes);
  EXPECT_DOUBLE_EQ(s.episodes.front().start, 2.0);  // 0 and 1 had the least impulse
  for (std::size_t k = 1; k < s.episodes.size(); ++k) EXPECT_LT(s.episodes[k - 1].start, s.episodes[k].start);
}

ObstaclesSummary obstacles_at(const std::string& name, double duration, double dt) {
  Scenario scenario = load_scenario(test::scenarios_dir() / (name + ".json"));
  scenario.simulation.duration = duration;
  scenario.simulation.timestep = dt;
  return *simulate(scenario, compute_mass_properties(scenario)).summary.obstacles;
}

// obstacle-corridor-blocked, its first 40 s at two time steps: the team
// presses the payload on both walls, an episode on each. How the push
// shares between the two walls jitters with the step (6 % here), their sum
// does not: the impulses and mean forces summed over the episodes agree
// within 0.5 % (the run gives 0.01 %), while the largest one step's force
// is the impact's impulse over that step.
TEST(MeasuresTest, ContactEpisodesGiveTheSameImpulseAndMeanForceAtTwoTimeSteps) {
  std::vector<ObstaclesSummary> runs = {obstacles_at("obstacle-corridor-blocked", 40.0, 0.002),
                                        obstacles_at("obstacle-corridor-blocked", 40.0, 0.001)};
  std::vector<double> impulse, mean_force;
  for (const ObstaclesSummary& o : runs) {
    ASSERT_EQ(o.contact_episodes, 2);
    double j = 0.0, f = 0.0;
    for (const ContactEpisode& e : o.episodes) {
      j += e.impulse;
      f += e.mean_force;
      EXPECT_GT(e.duration, 30.0);  // pressed from t = 7.2 s to the end
    }
    impulse.push_back(j);
    mean_force.push_back(f);
    EXPECT_NEAR(j, o.contact_impulse, 1e-9 * o.contact_impulse);  // every episode is listed
  }
  EXPECT_NEAR(impulse[1], impulse[0], 0.005 * impulse[0]);
  EXPECT_NEAR(mean_force[1], mean_force[0], 0.005 * mean_force[0]);
}

// obstacle-wall-contact: one impact, over in one step. Its impulse is the
// same at both steps within 1 % (the run gives 0.1 %); its mean force, like
// the per-step peak, is that impulse over one step and doubles as the step
// halves, which is why tables show the impulse.
TEST(MeasuresTest, AnImpactsImpulseDoesNotDependOnTheTimeStep) {
  const ObstaclesSummary coarse = obstacles_at("obstacle-wall-contact", 5.0, 0.002);
  const ObstaclesSummary fine = obstacles_at("obstacle-wall-contact", 5.0, 0.001);
  ASSERT_EQ(coarse.episodes.size(), 1u);
  ASSERT_EQ(fine.episodes.size(), 1u);
  EXPECT_NEAR(fine.episodes[0].impulse, coarse.episodes[0].impulse, 0.01 * coarse.episodes[0].impulse);
  EXPECT_GT(fine.peak_normal_force, 1.5 * coarse.peak_normal_force);
}

// Every new summary figure is written and read back as it was (the numbers
// in full precision, as the summary keeps them): the episodes of a contact,
// the most clipped robot of a thrust limit, and tracking and attitude
// figures set by hand.
TEST(MeasuresTest, TheNewSummaryFiguresReadBackFromTheFile) {
  const fs::path dir = fs::temp_directory_path() / "cotransport-measures-test";
  fs::create_directories(dir);
  for (const char* name : {"obstacle-wall-contact", "astrobee-2-box-4-limits"}) {
    Scenario scenario = load_scenario(test::scenarios_dir() / (std::string(name) + ".json"));
    scenario.simulation.duration = 10.0;
    const MassProperties mass = compute_mass_properties(scenario);
    Trajectory tr = simulate(scenario, mass);
    tr.summary.tracking = TrackingSummary{180.0, 0.34, 0.41, 99.3, 0.3333, 179.9, 0.0333, 0.33};
    tr.summary.attitude = AttitudeSummary{1.4e-4, std::nullopt};
    const Trajectory back = read_trajectory_file(write_trajectory_file(dir, tr, scenario, mass));
    for (const Measure& m : measures())
      EXPECT_EQ(measure_field(m.value(back)), measure_field(m.value(tr))) << name << ": " << m.name;
    EXPECT_EQ(back.summary.tracking->error_max_time, 99.3);
    EXPECT_EQ(back.summary.tracking->speed, 0.0333);
    EXPECT_FALSE(back.summary.attitude->predicted_final_error);
    if (tr.summary.obstacles) {
      ASSERT_EQ(tr.summary.obstacles->episodes.size(), 1u);
      const ContactEpisode &a = tr.summary.obstacles->episodes[0], &b = back.summary.obstacles->episodes[0];
      EXPECT_EQ(b.pair.obstacle, a.pair.obstacle);
      EXPECT_EQ(b.pair.part, a.pair.part);
      EXPECT_EQ(b.start, a.start);
      EXPECT_EQ(b.duration, a.duration);
      EXPECT_EQ(back.summary.obstacles->contact_episodes, 1);
    } else {
      ASSERT_TRUE(back.summary.effects->most_clipped);
      EXPECT_EQ(back.summary.effects->most_clipped->axis, tr.summary.effects->most_clipped->axis);
    }
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cot

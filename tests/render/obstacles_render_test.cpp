// What the video shows of obstacles and moving targets: the obstacles drawn
// see-through where they are, contacts flashed where and when they happen,
// the reference path and r(t) at now, |e_o| to the reference, the
// clearance inset with the safety clearance as a line, and the facts.

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <utility>

#include "app/render/effects_overlay.h"
#include "app/render/frame_pipeline.h"
#include "app/render/look.h"
#include "app/render/obstacles_overlay.h"
#include "app/render/render.h"
#include "tests/render/render_test_support.h"

namespace cot::render {
namespace {

constexpr int kWidth = 1280, kHeight = 720;
constexpr std::size_t kContactFrame = 30;  // t = 10 s: frames are 1/3 s apart

// A sphere near the end of the box team's path, off it, for the team to pass.
const Vec3 kObstacleCentre(0.4, 0.3, 0.2);
constexpr double kObstacleRadius = 0.3;

// The render tests' box team with a sphere obstacle, a contact with it at
// frame kContactFrame only (the payload's part), a clearance that falls and
// rises, a safety clearance, and a reference r(t) 0.8 m above O.
Trajectory obstacle_team_trajectory() {
  Trajectory trajectory = test::box_team_trajectory();
  PayloadPart sphere;
  sphere.kind = PayloadPart::Kind::kSphere;
  sphere.radius = kObstacleRadius;
  sphere.position = kObstacleCentre;
  trajectory.geometry.obstacles = {{"rock", sphere}};
  ObstaclesSummary obstacles;
  obstacles.min_clearance_time = 10.0;
  obstacles.first_contact_time = 10.0;
  obstacles.first_contact_pair = ClearancePair{0, kPayloadPart};
  obstacles.contact_events = 1;
  obstacles.peak_normal_force = 4.5;
  obstacles.contact_impulse = 0.2;
  obstacles.episodes = {{ClearancePair{0, kPayloadPart}, 10.0, 0.05, 0.2, 4.0}};
  obstacles.outcome = "blocked";
  trajectory.summary.obstacles = obstacles;
  trajectory.safety_clearance = 0.3;
  trajectory.reference = Reference{"linear", {{0.0, Vec3(2, 1.5, 1.8), std::nullopt}, {20.0, Vec3(0.05, 0, 0.8), {}}}};
  for (std::size_t k = 0; k < trajectory.frame_count(); ++k) {
    trajectory.clearance.push_back(0.05 * std::abs(static_cast<double>(k) - kContactFrame));
    trajectory.clearance_pair.push_back({0, kPayloadPart});
    trajectory.contacts.emplace_back();
    if (k == kContactFrame)
      trajectory.contacts.back().push_back(
          {0, kPayloadPart, kObstacleCentre + Vec3(0, 0, kObstacleRadius), Vec3(0, 0, 1), 4.5});
    trajectory.reference_position.push_back(trajectory.payload_position[k] + Vec3(0, 0, 0.8));
  }
  return trajectory;
}

double distance(const cv::Vec3b& a, const cv::Scalar& b) {
  double sum = 0.0;
  for (int i = 0; i < 3; ++i) sum += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(sum);
}

cv::Scalar scalar(const cv::Vec3b& v) { return {double(v[0]), double(v[1]), double(v[2])}; }

// The least distance to `colour` of the pixels within `radius` of `at`.
double nearest(const cv::Mat& bgr, cv::Point at, const cv::Scalar& colour, int radius = 1) {
  double best = 1e9;
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx)
      best = std::min(best, distance(bgr.at<cv::Vec3b>(at.y + dy, at.x + dx), colour));
  return best;
}

// The frame at `time` and the camera the pipeline used for it.
struct Frame {
  cv::Mat bgr;
  Camera camera;
};

Frame render_at(const EglContext& context, const Trajectory& trajectory, double time, CameraMode mode,
                bool overlay = true, InsetPlot inset = InsetPlot::kError, double speed = 1.0) {
  PipelineSettings settings;
  settings.speed = speed;
  settings.width = kWidth;
  settings.height = kHeight;
  settings.camera = mode;
  settings.overlay = overlay;
  settings.overlay_options.inset = inset;
  Frame frame;
  render_frames(context, trajectory, settings, FrameSchedule{1, time, time},
                [&](const cv::Mat& bgr, long long) { frame.bgr = bgr.clone(); });
  const double aspect = double(kWidth) / kHeight;
  if (mode == CameraMode::kFollow) {
    frame.camera = follow_camera(sample_scene(trajectory, time), team_radius(trajectory), aspect);
  } else {
    // As frame_pipeline.cpp frames it.
    const SceneLayout layout = scene_layout(trajectory);
    std::vector<Vec3> marks = {trajectory.target, layout.axes_origin,
                               layout.axes_origin + layout.axes_length * Vec3::UnitZ()};
    marks.insert(marks.end(), trajectory.reference_position.begin(), trajectory.reference_position.end());
    frame.camera = overview_camera(trajectory.payload_position, team_radius(trajectory), marks, aspect);
  }
  return frame;
}

// The inset, bottom right (30 % × 27 % of the frame, 1.5 % of its height from the edges).
cv::Rect inset_rect() {
  const int width = static_cast<int>(0.30 * kWidth), height = static_cast<int>(0.27 * kHeight);
  const int margin = static_cast<int>(0.015 * kHeight);
  return {kWidth - width - margin, kHeight - height - margin, width, height};
}

// Pixels of `rect` within 40 of `colour` (of 441: a line's pure core and a sliver of blending).
int pixels_of(const cv::Mat& bgr, const cv::Rect& rect, const cv::Scalar& colour) {
  int count = 0;
  for (int y = rect.y; y < rect.y + rect.height; ++y)
    for (int x = rect.x; x < rect.x + rect.width; ++x)
      if (distance(bgr.at<cv::Vec3b>(y, x), colour) < 40.0) ++count;
  return count;
}

cv::Point pixel_of(const Frame& frame, const Vec3& p) {
  const Eigen::Vector3d q = frame.camera.project(p, kWidth, kHeight);
  return {static_cast<int>(q.x()), static_cast<int>(q.y())};
}

TEST(ObstacleScene, ErrorIsToTheReferenceWhichIsLerpedBetweenFrames) {
  const Trajectory trajectory = obstacle_team_trajectory();
  // Halfway between frames 3 and 4 (t = 1 and 4/3 s).
  const SceneState state = sample_scene(trajectory, 7.0 / 6.0);
  const Vec3 expected = 0.5 * (trajectory.reference_position[3] + trajectory.reference_position[4]);
  EXPECT_NEAR((state.reference - expected).norm(), 0.0, 1e-12);
  // O lies 0.8 m below the reference at every frame, and (lerped alike) between them.
  EXPECT_NEAR(state.error_norm, 0.8, 1e-12);
  // A fixed target: the error is to the target, as before.
  const SceneState fixed = sample_scene(test::box_team_trajectory(), 7.0 / 6.0);
  EXPECT_NEAR(fixed.error_norm, fixed.p_WO.norm(), 1e-12);
  EXPECT_TRUE(std::isnan(fixed.clearance));
  EXPECT_TRUE(fixed.contacts.empty());
}

TEST(ObstacleScene, AContactIsMarkedWhileInForceThenRingsForTheFlashTime) {
  Trajectory trajectory = obstacle_team_trajectory();
  const double t = trajectory.t[kContactFrame], step = trajectory.t[1];
  const double flash = look().contact_flash;
  ASSERT_LT(flash, 2.0 * step) << "the cases below assume the flash ends within two frames";
  const auto marks = [&](double time) { return contact_marks(trajectory, time, flash); };
  ASSERT_EQ(marks(t).size(), 2u);  // in force, and its ring, age 0
  EXPECT_TRUE(marks(t)[0].in_force);
  EXPECT_FALSE(marks(t)[1].in_force);
  EXPECT_EQ(marks(t)[0].point, trajectory.contacts[kContactFrame][0].point);
  // The next frame has no contact: a ring only, aged since the contact's frame.
  const double later = t + step + 0.01;
  ASSERT_LT(later - t, flash) << "the flash must outlast a frame";
  ASSERT_EQ(marks(later).size(), 1u);
  EXPECT_FALSE(marks(later)[0].in_force);
  EXPECT_NEAR(marks(later)[0].age, later - t, 1e-12);
  EXPECT_NEAR(marks(later)[0].fade, (later - t) / flash, 1e-12);
  // Just before the contact and once the flash is over: nothing.
  EXPECT_TRUE(marks(t - 0.01).empty());
  EXPECT_TRUE(marks(t + flash + 0.01).empty());
  // A contact that goes on rings once, when it begins: three frames in force,
  // at the last of them the mark and no ring (it began 2 frames, > flash, before).
  for (std::size_t k = kContactFrame + 1; k <= kContactFrame + 2; ++k)
    trajectory.contacts[k] = trajectory.contacts[kContactFrame];
  const auto lasting = marks(trajectory.t[kContactFrame + 2]);
  ASSERT_EQ(lasting.size(), 1u);
  EXPECT_TRUE(lasting[0].in_force);
  // Another part touching the same obstacle is a contact of its own, and rings.
  trajectory.contacts[kContactFrame + 2].push_back({0, 1, Vec3(1, 1, 1), Vec3(0, 0, 1), 1.0});
  EXPECT_EQ(marks(trajectory.t[kContactFrame + 2]).size(), 3u);
  // A longer flash (a video at 10×) keeps the ring past look()'s seconds, and ends too.
  const Trajectory once = obstacle_team_trajectory();
  ASSERT_EQ(contact_marks(once, t + flash + 0.01, 10.0 * flash).size(), 1u);
  EXPECT_NEAR(contact_marks(once, t + flash + 0.01, 10.0 * flash)[0].fade, (flash + 0.01) / (10.0 * flash), 1e-12);
  EXPECT_TRUE(contact_marks(once, t + 10.0 * flash + 0.01, 10.0 * flash).empty());
  // Without obstacles: none.
  EXPECT_TRUE(contact_marks(test::box_team_trajectory(), t, flash).empty());
}

// A frame whose own step had no contact but a later step before the next
// frame had (frames.contacts_between, a short impact) shows that one, as if
// its own: marked, and ringing, for the flash time; a frame with contacts of
// its own shows only those. Times to 1e-12 s.
TEST(ObstacleScene, AContactBetweenFramesIsFlashedAtItsFrame) {
  Trajectory trajectory = obstacle_team_trajectory();
  trajectory.contacts_between.resize(trajectory.frame_count());
  std::swap(trajectory.contacts[kContactFrame], trajectory.contacts_between[kContactFrame]);
  const double t = trajectory.t[kContactFrame], flash = look().contact_flash;
  const auto marks = contact_marks(trajectory, t + 0.01, flash);
  ASSERT_EQ(marks.size(), 2u);
  EXPECT_TRUE(marks[0].in_force);
  EXPECT_EQ(marks[0].point, trajectory.contacts_between[kContactFrame][0].point);
  EXPECT_FALSE(marks[1].in_force);
  EXPECT_NEAR(marks[1].age, 0.01, 1e-12);
  // Its own contact elsewhere: the between one is not shown.
  trajectory.contacts[kContactFrame] = {{0, 1, Vec3(1, 1, 1), Vec3(0, 0, 1), 1.0}};
  const auto own = contact_marks(trajectory, t, flash);
  ASSERT_EQ(own.size(), 2u);
  for (const ContactMark& mark : own) EXPECT_EQ(mark.point, Vec3(1, 1, 1));
}

// The scene at `time` with its contacts, as the pipeline samples it at 1×.
SceneState scene_at(const Trajectory& trajectory, double time) {
  SceneState state = sample_scene(trajectory, time);
  state.contacts = contact_marks(trajectory, time, look().contact_flash);
  return state;
}

TEST(ObstacleScene, TheFactsSayTheClearanceTheContactsAndTheOutcome) {
  const Trajectory trajectory = obstacle_team_trajectory();
  const auto lines = obstacle_facts(trajectory, scene_at(trajectory, trajectory.t[kContactFrame]));
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[0], "reference: 2 waypoints, linear");
  EXPECT_EQ(lines[1], "clearance = 0.0000 m (least 0.0000 m at 10.00 s)");
  EXPECT_EQ(lines[2], "contacts: 1 now; first at 10.00 s, 1 event");
  EXPECT_EQ(lines[3], "largest contact: 0.2 N·s over 0.05 s, mean 4 N");
  EXPECT_EQ(lines[4], "outcome: blocked");
  Trajectory untouched = trajectory;
  untouched.summary.obstacles->first_contact_time.reset();
  untouched.summary.obstacles->outcome = "reached";
  const auto quiet = obstacle_facts(untouched, scene_at(untouched, 0.0));
  ASSERT_EQ(quiet.size(), 4u);
  EXPECT_EQ(quiet[1], "clearance = 1.5000 m (least 0.0000 m at 10.00 s)");
  EXPECT_EQ(quiet[2], "contacts: none in the run");
  EXPECT_EQ(quiet[3], "outcome: reached");
  EXPECT_TRUE(obstacle_facts(test::box_team_trajectory(), sample_scene(test::box_team_trajectory(), 0.0)).empty());
}

// The per-step peak grows as 1/dt for one impact: the facts show the episode
// of the largest impulse, not the first nor the peak, and name the peak as a
// step's only in a file that lists no episodes.
TEST(ObstacleScene, TheContactFactsShowTheLargestEpisodeNotThePerStepPeak) {
  Trajectory trajectory = obstacle_team_trajectory();
  auto& o = *trajectory.summary.obstacles;
  o.contact_events = 2;
  o.episodes = {{ClearancePair{0, kPayloadPart}, 10.0, 0.05, 0.2, 4.0},
                {ClearancePair{0, kPayloadPart}, 12.0, 0.4, 1.2, 3.0},
                {ClearancePair{0, kPayloadPart}, 14.0, 0.01, 0.1, 10.0}};
  const SceneState state = scene_at(trajectory, trajectory.t[kContactFrame]);
  auto lines = obstacle_facts(trajectory, state);
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[2], "contacts: 1 now; first at 10.00 s, 2 events");
  EXPECT_EQ(lines[3], "largest contact: 1.2 N·s over 0.4 s, mean 3 N");
  o.episodes.clear();
  lines = obstacle_facts(trajectory, state);
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[3], "contact force: 4.5 N at most in one step");
}

TEST(ObstacleScene, TheClearanceInsetRefusesATrajectoryWithoutObstacles) {
  RenderOptions options;
  options.inset = InsetPlot::kClearance;
  const test::ScratchDir scratch;
  try {
    render_trajectory(test::box_team_trajectory(), scratch.path(), options);
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--inset clearance needs obstacles, and trajectory 'box-team' has none"),
              std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(test::folder_entries(scratch.path()).empty()) << "refused, yet something was written";
}

using ObstaclesRenderTest = test::EglTest;

TEST_F(ObstaclesRenderTest, TheObstacleIsDrawnSeeThroughWhereItIs) {
  const Trajectory with = obstacle_team_trajectory();
  Trajectory without = with;
  without.geometry.obstacles.clear();
  // At t = 0 the team is at the start, far from the sphere; the bare scene.
  const Frame a = render_at(*context_, with, 0.0, CameraMode::kOverview, false);
  const Frame b = render_at(*context_, without, 0.0, CameraMode::kOverview, false);
  const cv::Point centre = pixel_of(a, kObstacleCentre);
  ASSERT_TRUE(cv::Rect(0, 0, kWidth, kHeight).contains(centre));
  const cv::Vec3b seen = a.bgr.at<cv::Vec3b>(centre), before = b.bgr.at<cv::Vec3b>(centre);
  // Blended: nearer the obstacle's colour than the scene behind it, and
  // unlike it (the background is some 120 from the obstacle's colour; with
  // opacity 0.55 and shading the blend moves at least 40 towards it).
  EXPECT_GT(distance(seen, scalar(before)), 40.0) << seen << " vs " << before;
  EXPECT_LT(distance(seen, bgr_of(look().obstacle)), distance(before, bgr_of(look().obstacle))) << seen;
  // Beyond its outline (1.5 radii from the centre, sideways on the screen) the scene is as it was.
  const Vec3 right = (a.camera.look_at - a.camera.eye).cross(Vec3::UnitZ()).normalized();
  const cv::Point edge = pixel_of(a, kObstacleCentre + 1.5 * kObstacleRadius * right);
  EXPECT_LT(distance(a.bgr.at<cv::Vec3b>(edge), scalar(b.bgr.at<cv::Vec3b>(edge))), 3.0);
}

TEST_F(ObstaclesRenderTest, AContactFlashesAtItsPointWhenItHappens) {
  const Trajectory trajectory = obstacle_team_trajectory();
  const double t = trajectory.t[kContactFrame];
  const cv::Scalar contact = bgr_of(look().contact);
  const Vec3 point = trajectory.contacts[kContactFrame][0].point;
  // In force: a disc of the contact colour at the point. The follow camera
  // puts it near the middle of the frame, clear of the panel and the inset.
  const Frame now = render_at(*context_, trajectory, t, CameraMode::kFollow);
  EXPECT_LT(nearest(now.bgr, pixel_of(now, point), contact), 40.0) << now.bgr.at<cv::Vec3b>(pixel_of(now, point));
  // After it, a ring: the point itself clear, contact colour on a circle about it.
  const double age = 0.4;
  ASSERT_LT(age, look().contact_flash);
  const Frame after = render_at(*context_, trajectory, t + age, CameraMode::kFollow);
  const cv::Point centre = pixel_of(after, point);
  EXPECT_GT(nearest(after.bgr, centre, contact), 60.0);
  const double radius = look().contact_radius * (1.0 + 2.0 * age / look().contact_flash);
  const cv::Rect around(centre.x - int(radius) - 3, centre.y - int(radius) - 3, 2 * int(radius) + 7,
                        2 * int(radius) + 7);
  // A 1 px ring of that radius: some 2πr pixels, half of them clearly its colour.
  EXPECT_GT(pixels_of(after.bgr, around, contact), static_cast<int>(M_PI * radius)) << "no ring";
  // Before it and once the flash is over: none of that colour there.
  // (The follow camera moves with O, which moves little in 0.6 s here: a few pixels.)
  const Frame before = render_at(*context_, trajectory, t - 0.2, CameraMode::kFollow);
  EXPECT_EQ(pixels_of(before.bgr, around, contact), 0);
  const Frame over = render_at(*context_, trajectory, t + look().contact_flash + 0.1, CameraMode::kFollow);
  EXPECT_EQ(pixels_of(over.bgr, around, contact), 0);
  // A video at 10× flashes for look().contact_flash seconds of the video:
  // ten times as long in simulated time, so that the ring is still there.
  const Frame fast = render_at(*context_, trajectory, t + look().contact_flash + 0.1, CameraMode::kFollow, true,
                               InsetPlot::kError, 10.0);
  EXPECT_GT(pixels_of(fast.bgr, around, contact), 0) << "the flash ended in simulated time at 10x";
}

TEST_F(ObstaclesRenderTest, TheReferencePathIsDrawnWholeAndRNowMarked) {
  const Trajectory trajectory = obstacle_team_trajectory();
  Trajectory fixed = trajectory;
  fixed.reference.reset();
  fixed.reference_position.clear();
  const cv::Scalar colour = bgr_of(look().reference_path);
  // At t = 20 s the team is at the end; the path near the start (frame 6,
  // t = 2 s, and halfway to frame 7) is far from it, drawn in its colour.
  const Frame with = render_at(*context_, trajectory, 20.0, CameraMode::kOverview, false);
  const Vec3 halfway = 0.5 * (trajectory.reference_position[6] + trajectory.reference_position[7]);
  for (const Vec3& p : {trajectory.reference_position[6], halfway})
    EXPECT_LT(nearest(with.bgr, pixel_of(with, p), colour), 40.0) << with.bgr.at<cv::Vec3b>(pixel_of(with, p));
  // A fixed target has no such path: the same pixels hold none of its colour.
  const Frame without = render_at(*context_, fixed, 20.0, CameraMode::kOverview, false);
  EXPECT_GT(nearest(without.bgr, pixel_of(with, trajectory.reference_position[6]), colour), 60.0);
  // The overlay marks r(t) at now with a ring, 6 px in radius at 720 rows:
  // about it, many more pixels of its colour than the path alone has there.
  const Frame marked = render_at(*context_, trajectory, 2.0, CameraMode::kFollow);
  const Frame bare = render_at(*context_, trajectory, 2.0, CameraMode::kFollow, false);
  const cv::Point r = pixel_of(marked, trajectory.reference_position[6]);
  const cv::Rect around(r.x - 8, r.y - 8, 17, 17);
  // A 2 px ring of 6 px radius: some 75 pixels, half of them clearly its colour.
  EXPECT_GT(pixels_of(marked.bgr, around, colour), pixels_of(bare.bgr, around, colour) + 30);
}

TEST_F(ObstaclesRenderTest, TheClearanceInsetDrawsTheClearanceAndTheSafetyLine) {
  const Trajectory trajectory = obstacle_team_trajectory();
  const Frame error = render_at(*context_, trajectory, 20.0, CameraMode::kFollow, true);
  const Frame clearance = render_at(*context_, trajectory, 20.0, CameraMode::kFollow, true, InsetPlot::kClearance);
  const cv::Rect inset = inset_rect();
  const cv::Scalar curve = bgr_of(look().clearance), safety = bgr_of(look().safety_clearance);
  // The curve, 2 px across the plot's ~310 px twice over (down and up):
  // hundreds of pixels. The level is dashed (half of it drawn) and 1.5 px
  // thin, so that anti-aliasing leaves about one pixel in two of its ~155
  // drawn columns within 40 of its colour (82 measured with Mesa's
  // llvmpipe): 60 needs most of it.
  EXPECT_GT(pixels_of(clearance.bgr, inset, curve), 400);
  EXPECT_GT(pixels_of(clearance.bgr, inset, safety), 60);
  EXPECT_EQ(pixels_of(error.bgr, inset, curve), 0);
  EXPECT_EQ(pixels_of(error.bgr, inset, safety), 0);
  // The curve reaches its lowest (0 at t = 10 s) below the safety line,
  // which is below the curve's start (1.5 m at t = 0).
  const auto lowest_row = [&](const cv::Scalar& colour, double from, double to) {
    const int left = inset.x + static_cast<int>((from / 20.0) * inset.width);
    const int right = inset.x + static_cast<int>((to / 20.0) * inset.width);
    for (int y = inset.y + inset.height - 1; y >= inset.y; --y)
      for (int x = left; x < right; ++x)
        if (distance(clearance.bgr.at<cv::Vec3b>(y, x), colour) < 40.0) return y;
    return inset.y;
  };
  const int safety_row = lowest_row(safety, 8.0, 16.0);
  EXPECT_GT(lowest_row(curve, 9.0, 11.0), safety_row + 10);
  // Without a safety stage: no line.
  Trajectory unsafe = trajectory;
  unsafe.safety_clearance.reset();
  const Frame plain = render_at(*context_, unsafe, 20.0, CameraMode::kFollow, true, InsetPlot::kClearance);
  EXPECT_EQ(pixels_of(plain.bgr, inset, safety), 0);
}

}  // namespace
}  // namespace cot::render

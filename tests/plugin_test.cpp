// Controller plug-ins (docs/controllers.md): the loader and each failure the
// spec lists, against the test plug-in (tests/plugins/test_plugin.c) and the
// example my-pd.

#include <gtest/gtest.h>

#include <cmath>

#include "controllers/plugin_controller.h"

namespace cot::controllers {
namespace {

// Must throw a ControllerError whose message holds every one of `parts`.
template <class F>
void expect_failure(F&& f, std::initializer_list<std::string> parts) {
  try {
    f();
    FAIL() << "no ControllerError";
  } catch (const ControllerError& e) {
    const std::string message = e.what();
    for (const auto& part : parts)
      EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' not in: " << message;
  }
}

Sensing at_time(double t) {
  Sensing s{};
  s.time = t;
  s.orientation[0] = s.initial_orientation[0] = s.target_rotation[0] = 1.0;
  return s;
}

TEST(Plugin, MyPdComputesThePdLaw) {
  PluginController pd(PluginLibrary::open(COTRANSPORT_MY_PD_PLUGIN), R"({"kd":5,"kp":0.5})");
  Sensing s = at_time(0.0);
  s.position[0] = 1.0;
  s.velocity[1] = 0.1;
  s.target_position[2] = 0.5;
  const Command u = pd.compute(s);
  // The same expression as the built-in, so the same bits.
  EXPECT_EQ(u.force[0], -5.0 * 0.0 - 0.5 * (1.0 - 0.0));
  EXPECT_EQ(u.force[1], -5.0 * 0.1 - 0.5 * (0.0 - 0.0));
  EXPECT_EQ(u.force[2], -5.0 * 0.0 - 0.5 * (0.0 - 0.5));
  for (double tau : u.torque) EXPECT_EQ(tau, 0.0);
}

TEST(Plugin, MyPdPushesAgainstItsGripForceInTheWorldFrame) {
  PluginController pd(PluginLibrary::open(COTRANSPORT_MY_PD_PLUGIN), R"({"grip_gain":0.5,"kd":5,"kp":0.5})");
  Sensing s = at_time(0.0);
  // Turned 90° about z: the robot's x is the world's y.
  s.orientation[0] = std::sqrt(0.5);
  s.orientation[3] = std::sqrt(0.5);
  s.has_grip = 1;
  s.grip_force[0] = 2.0;
  const Command u = pd.compute(s);
  EXPECT_NEAR(u.force[0], 0.0, 1e-15);  // rotation round-off only
  EXPECT_NEAR(u.force[1], -1.0, 1e-15);
  s.has_grip = 0;
  expect_failure([&] { pd.compute(s); }, {"libmy-pd.so", "robot.sensing.grip"});
}

TEST(Plugin, InstancesKeepTheirOwnState) {
  const auto library = PluginLibrary::open(COTRANSPORT_TEST_PLUGIN);
  PluginController a(library, R"({"mode":"one-per-robot"})");
  PluginController b(library, R"({"mode":"one-per-robot"})");
  a.compute(at_time(0.0));
  b.compute(at_time(0.0));  // another instance: its own last time
  expect_failure([&] { a.compute(at_time(0.0)); }, {"instance shared"});
}

TEST(Plugin, EachFailureNamesTheLibraryAndThePluginsMessage) {
  expect_failure([] { PluginLibrary::open("/nonexistent/libnothing.so"); },
                 {"/nonexistent/libnothing.so", "cannot be opened"});
  expect_failure([] { PluginLibrary::open(COTRANSPORT_TEST_PLUGIN_NO_EXPORT); },
                 {COTRANSPORT_TEST_PLUGIN_NO_EXPORT, "exports no cot_controller_plugin()"});
  expect_failure([] { PluginLibrary::open(COTRANSPORT_TEST_PLUGIN_ABI2); },
                 {COTRANSPORT_TEST_PLUGIN_ABI2, "controller ABI 2", "loads 1"});
  const auto library = PluginLibrary::open(COTRANSPORT_TEST_PLUGIN);
  expect_failure([&] { PluginController(library, R"({"mode":"create-fails"})"); },
                 {COTRANSPORT_TEST_PLUGIN, "create failed", "asked to fail in create"});
  expect_failure([&] { PluginController(library, "{}"); }, {"create failed", "params need a mode"});
  // compute fails, and returns a NaN, from t = 0.5 s: before that all is well.
  PluginController failing(library, R"({"mode":"compute-fails"})");
  failing.compute(at_time(0.49));
  expect_failure([&] { failing.compute(at_time(0.5)); },
                 {COTRANSPORT_TEST_PLUGIN, "compute failed", "status 7", "asked to fail in compute"});
  PluginController nan(library, R"({"mode":"nan"})");
  nan.compute(at_time(0.49));
  expect_failure([&] { nan.compute(at_time(0.5)); }, {COTRANSPORT_TEST_PLUGIN, "non-finite"});
}

}  // namespace
}  // namespace cot::controllers

#pragma once
// Controllers from shared libraries (docs/controllers.md): the library
// exports cot_controller_plugin() (controllers/cotransport_controller.h),
// and each robot gets its own instance, created from the scenario's
// `controller.params` as compact JSON text. Every failure is a
// ControllerError naming the library and the plug-in's own message; the
// step loop adds the robot.

#include <memory>
#include <string>

#include "controllers/controller.h"
#include "controllers/cotransport_controller.h"

namespace cot::controllers {

// One opened library, shared by the instances made from it (and by a
// campaign's threads: dlopen counts its references, the table is read only).
class PluginLibrary {
 public:
  // @throws ControllerError when the library cannot be opened, lacks the
  // symbol, returns no table or another ABI version, or a table without a
  // create, compute or destroy.
  static std::shared_ptr<const PluginLibrary> open(const std::string& path);
  ~PluginLibrary();
  PluginLibrary(const PluginLibrary&) = delete;
  PluginLibrary& operator=(const PluginLibrary&) = delete;

  const std::string& path() const { return path_; }
  const cot_controller_api& api() const { return *api_; }

 private:
  PluginLibrary(std::string path, void* handle, const cot_controller_api* api)
      : path_(std::move(path)), handle_(handle), api_(api) {}
  std::string path_;
  void* handle_;
  const cot_controller_api* api_;
};

// One robot's instance of a plug-in.
class PluginController final : public Controller {
 public:
  // @throws ControllerError when `create` returns NULL.
  PluginController(std::shared_ptr<const PluginLibrary> library, const std::string& params_json);
  ~PluginController() override;
  PluginController(const PluginController&) = delete;
  PluginController& operator=(const PluginController&) = delete;

  // @throws ControllerError when `compute` returns nonzero or a non-finite
  // number.
  Command compute(const Sensing& sensing) override;

 private:
  std::shared_ptr<const PluginLibrary> library_;
  void* self_;
};

// The registry's entry: opens config.library_path (dlopen counts the
// references, so every robot's open is cheap) and creates one instance.
std::unique_ptr<Controller> make_plugin_controller(const ControllerConfig& config);

}  // namespace cot::controllers

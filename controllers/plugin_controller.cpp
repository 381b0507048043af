#include "controllers/plugin_controller.h"

#include <dlfcn.h>

namespace cot::controllers {

namespace {

// Room for the plug-in's message; it is cut, always terminated, past that.
constexpr unsigned long kErrorSize = 512;

[[noreturn]] void fail(const std::string& library, const std::string& problem) {
  throw ControllerError("plug-in " + library + ": " + problem);
}

// The plug-in's message, or a stand-in when it left the buffer empty.
std::string message_of(const char* buffer) {
  return buffer[0] != '\0' ? std::string(buffer) : std::string("(the plug-in gave no message)");
}

}  // namespace

std::shared_ptr<const PluginLibrary> PluginLibrary::open(const std::string& path) {
  // RTLD_LOCAL: one plug-in's symbols never bind to another's or to ours.
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) fail(path, std::string("cannot be opened: ") + dlerror());
  auto close_and_fail = [&](const std::string& problem) {
    dlclose(handle);
    fail(path, problem);
  };
  using Entry = const cot_controller_api* (*)();
  void* symbol = dlsym(handle, "cot_controller_plugin");
  if (symbol == nullptr) close_and_fail("exports no cot_controller_plugin()");
  const cot_controller_api* api = reinterpret_cast<Entry>(symbol)();
  if (api == nullptr) close_and_fail("cot_controller_plugin() returned NULL");
  if (api->abi_version != COT_CONTROLLER_ABI_VERSION)
    close_and_fail("was built for controller ABI " + std::to_string(api->abi_version) + ", this cotransport loads " +
                   std::to_string(COT_CONTROLLER_ABI_VERSION) +
                   " (rebuild it against controllers/cotransport_controller.h)");
  if (api->create == nullptr || api->compute == nullptr || api->destroy == nullptr)
    close_and_fail("its cot_controller_api lacks create, compute or destroy");
  return std::shared_ptr<const PluginLibrary>(new PluginLibrary(path, handle, api));
}

PluginLibrary::~PluginLibrary() { dlclose(handle_); }

PluginController::PluginController(std::shared_ptr<const PluginLibrary> library, const std::string& params_json)
    : library_(std::move(library)) {
  char error[kErrorSize] = "";
  self_ = library_->api().create(params_json.c_str(), error, kErrorSize);
  error[kErrorSize - 1] = '\0';
  if (self_ == nullptr) fail(library_->path(), "create failed: " + message_of(error));
}

PluginController::~PluginController() { library_->api().destroy(self_); }

Command PluginController::compute(const Sensing& sensing) {
  Command out{};
  char error[kErrorSize] = "";
  const int status = library_->api().compute(self_, &sensing, &out, error, kErrorSize);
  error[kErrorSize - 1] = '\0';
  if (status != 0)
    fail(library_->path(), "compute failed at t = " + std::to_string(sensing.time) + " s (status " +
                               std::to_string(status) + "): " + message_of(error));
  if (const auto problem = non_finite_problem(out, sensing.time)) fail(library_->path(), *problem);
  return out;
}

std::unique_ptr<Controller> make_plugin_controller(const ControllerConfig& config) {
  return std::make_unique<PluginController>(PluginLibrary::open(config.library_path), config.params);
}

}  // namespace cot::controllers

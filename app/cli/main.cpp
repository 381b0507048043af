// cotransport: simulate, render and check teams of free-flying robots that
// carry a payload in microgravity.

#include <atomic>
#include <iostream>
#include <new>
#include <string>
#include <vector>

#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "app/common/command_heap.h"
#include "app/common/json_node.h"

namespace {

struct Subcommand {
  const char* name;
  const char* summary;
  int (*run)(const std::vector<std::string>&);
};

const std::vector<Subcommand>& subcommands() {
  static const std::vector<Subcommand> list = {
      {"run", "simulate scenarios, write trajectories (and videos, and the viewer site)", cot::cli::run_command},
      {"verify", "simulate scenarios and check final errors against the theory and expectations",
       cot::cli::verify_command},
      {"site", "rebuild the web viewer site of an output folder from its trajectories", cot::cli::site_command},
      {"render", "render videos, snapshots and plots from trajectory files", cot::cli::render_command},
      {"export", "write the frames of trajectory files as CSV tables", cot::cli::export_command},
      {"campaign", "run a plan's trials (sweeps, Monte Carlo) on every core or in shards; merge them",
       cot::cli::campaign_command},
  };
  return list;
}

// Memory held back for the way out of a std::bad_alloc. The first
// allocation that fails frees it and throws, so that what runs while the
// exception unwinds has memory to use: nlohmann's json destructor allocates
// a vector as long as the array it frees (16 bytes an element), and a
// bad_alloc thrown from a destructor ends the process with SIGABRT. With it,
// main says "out of memory" and exits 3.
constexpr std::size_t kCushionBytes = std::size_t{64} << 20;
std::atomic<char*> cushion{nullptr};

void release_cushion_and_throw() {
  delete[] cushion.exchange(nullptr);
  throw std::bad_alloc();
}

void print_usage(std::ostream& out) {
  out << "usage: cotransport COMMAND [options]\n       cotransport --version\n\ncommands:\n";
  for (const auto& c : subcommands())
    out << "  " << c.name << std::string(10 - std::string(c.name).size(), ' ') << c.summary << "\n";
  out << "\n'cotransport COMMAND --help' describes a command.\n"
         "\nexit codes:\n"
         "  0  ok\n"
         "  1  a check failed (verify), or shards are missing (campaign merge)\n"
         "  2  bad input or usage: the message names the file, the key and the bad value\n"
         "  3  the environment or an internal step failed: no EGL display, a file that cannot be\n"
         "     written (the message gives the system's reason), the video encoder, memory;\n"
         "     a plug-in law that crashed, exited or ran past --timeout\n";
}

}  // namespace

int main(int argc, char** argv) {
  // Address space only: its pages are never touched. Where a limit allows
  // less, a smaller one (a small document needs little to be freed). Taken
  // before the heap is set up, so that it is not carved from the part
  // advised for huge pages.
  for (std::size_t bytes = kCushionBytes; bytes >= kCushionBytes / 64 && !cushion; bytes /= 2)
    cushion = new (std::nothrow) char[bytes];
  std::set_new_handler(release_cushion_and_throw);
  cot::set_up_command_heap();
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    print_usage(std::cerr);
    return cot::cli::kExitBadInput;
  }
  if (args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    print_usage(std::cout);
    return cot::cli::kExitOk;
  }
  if (args[0] == "--version") {
    std::cout << "cotransport " << COTRANSPORT_VERSION << "\n";
    return cot::cli::kExitOk;
  }
  for (const auto& c : subcommands()) {
    if (args[0] != c.name) continue;
    const std::vector<std::string> rest(args.begin() + 1, args.end());
    try {
      return c.run(rest);
    } catch (const cot::cli::UsageError& e) {
      std::cerr << "cotransport " << c.name << ": " << cot::printable(e.what()) << "\nTry 'cotransport " << c.name
                << " --help'.\n";
      return cot::cli::kExitBadInput;
    } catch (const cot::InputError& e) {
      std::cerr << "error: " << e.what() << "\n";
      return cot::cli::kExitBadInput;
    } catch (const std::bad_alloc&) {
      // Text that needs no memory: there may be none left to build a message.
      std::cerr << "cotransport " << c.name << ": out of memory\n";
      return cot::cli::kExitFailed;
    } catch (const std::exception& e) {
      std::cerr << "cotransport " << c.name << ": " << cot::printable(e.what()) << "\n";
      return cot::cli::kExitFailed;
    }
  }
  std::cerr << "cotransport: unknown command '" << cot::printable(args[0]) << "'\n";
  print_usage(std::cerr);
  return cot::cli::kExitBadInput;
}

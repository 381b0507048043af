#pragma once
// Running the built `cotransport` (or any command) from a test: its exit code
// and its output.

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace cot::test {

struct Result {
  int exit_code;
  std::string output;  // stdout and stderr
};

// Runs `command` in the shell; its output is stdout and stderr together.
inline Result run_shell(const std::string& command) {
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  std::string output;
  std::array<char, 4096> buffer{};
  while (std::fgets(buffer.data(), buffer.size(), pipe)) output += buffer.data();
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

// `environment` is put before the command, e.g. "LD_DEBUG=libs ".
inline Result cotransport(const std::string& args, const std::string& environment = "") {
  return run_shell(environment + std::string(COTRANSPORT_BINARY) + " " + args);
}

}  // namespace cot::test

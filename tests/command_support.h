#pragma once
// Running the built `cotransport` from a test: its exit code and its output.

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace cot::test {

struct Result {
  int exit_code;
  std::string output;  // stdout and stderr
};

// `environment` is put before the command, e.g. "LD_DEBUG=libs ".
inline Result cotransport(const std::string& args, const std::string& environment = "") {
  const std::string command = environment + std::string(COTRANSPORT_BINARY) + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  std::array<char, 4096> buffer{};
  while (std::fgets(buffer.data(), buffer.size(), pipe)) output += buffer.data();
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

}  // namespace cot::test

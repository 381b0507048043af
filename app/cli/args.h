#pragma once
// A small, strict command-line parser: every option is declared with its
// help text, anything undeclared is a usage error (exit code 2).

#include <stdexcept>
#include <string>
#include <vector>

namespace cot::cli {

// The process exit codes (README, `cotransport --help`).
enum ExitCode : int {
  kExitOk = 0,
  kExitCheckFailed = 1,  // a check of `verify` failed
  kExitBadInput = 2,     // bad input or usage: the message names the file, the key and the value
  kExitFailed = 3,       // the environment or an internal step failed: no EGL display, an I/O error, the encoder
};

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ArgParser {
 public:
  // `usage` is the synopsis after the program name, e.g. "run SCENARIO.json... [options]".
  ArgParser(std::string usage, std::string description);

  void flag(const std::string& name, bool* out, const std::string& help);
  void option(const std::string& name, std::string* out, const std::string& metavar, const std::string& help);
  // Collects the positional arguments; at least `minimum` of them.
  void positionals(std::vector<std::string>* out, std::size_t minimum);

  // Returns false after printing help for --help; @throws UsageError.
  bool parse(const std::vector<std::string>& args);
  std::string help() const;

 private:
  struct Spec {
    std::string name;
    std::string metavar;  // empty for a flag
    std::string help;
    bool* flag = nullptr;
    std::string* value = nullptr;
  };
  std::string usage_;
  std::string description_;
  std::vector<Spec> specs_;
  std::vector<std::string>* positionals_ = nullptr;
  std::size_t minimum_positionals_ = 0;
};

// Parses a number option; @throws UsageError naming the option and the value.
double parse_number(const std::string& option, const std::string& text);
// Parses a whole-number option in [low, high]; @throws UsageError naming the
// option, the range and the value.
long parse_whole_number(const std::string& option, const std::string& text, long low, long high);

// An output folder option: a usage error when `folder` is empty or names
// something that exists but is not a folder (a file, a device), as nothing
// could be written there; a folder that is missing is made later.
// @throws UsageError naming the option and the value.
void check_output_folder(const std::string& option, const std::string& folder);

}  // namespace cot::cli

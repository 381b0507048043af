#include "app/cli/args.h"

#include <iostream>
#include <set>
#include <sstream>

#include "app/common/number_text.h"

namespace cot::cli {

ArgParser::ArgParser(std::string usage, std::string description)
    : usage_(std::move(usage)), description_(std::move(description)) {}

void ArgParser::flag(const std::string& name, bool* out, const std::string& help) {
  specs_.push_back({name, "", help, out, nullptr});
}

void ArgParser::option(const std::string& name, std::string* out, const std::string& metavar, const std::string& help) {
  specs_.push_back({name, metavar, help, nullptr, out});
}

void ArgParser::positionals(std::vector<std::string>* out, std::size_t minimum) {
  positionals_ = out;
  minimum_positionals_ = minimum;
}

bool ArgParser::parse(const std::vector<std::string>& args) {
  std::set<std::string> given;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "--help" || arg == "-h") {
      std::cout << help();
      return false;
    }
    if (arg.size() > 1 && arg[0] == '-') {
      const auto eq = arg.find('=');
      const std::string name = arg.substr(0, eq);
      const Spec* spec = nullptr;
      for (const auto& s : specs_)
        if (s.name == name) spec = &s;
      if (!spec) throw UsageError("unknown option " + name);
      // Which of two values would be meant is a guess; a script that sets
      // an option twice has a mistake in it.
      if (!given.insert(name).second) throw UsageError(name + " is given twice");
      if (spec->flag) {
        if (eq != std::string::npos) throw UsageError(name + " takes no value");
        *spec->flag = true;
        continue;
      }
      if (eq == std::string::npos && i + 1 >= args.size())
        throw UsageError(name + " needs a value (" + spec->metavar + ")");
      *spec->value = eq != std::string::npos ? arg.substr(eq + 1) : args[++i];
      // An empty value is what a script's unset variable gives ("--shard
      // $TASK"): an error, not the option left out.
      if (spec->value->empty()) throw UsageError(name + " needs a value (" + spec->metavar + "), got an empty one");
      continue;
    }
    if (!positionals_) throw UsageError("unexpected argument " + arg);
    positionals_->push_back(arg);
  }
  if (positionals_ && positionals_->size() < minimum_positionals_) throw UsageError("missing arguments");
  return true;
}

std::string ArgParser::help() const {
  std::ostringstream out;
  out << "usage: cotransport " << usage_ << "\n\n" << description_ << "\n";
  if (!specs_.empty()) out << "\noptions:\n";
  for (const auto& s : specs_) {
    std::string left = "  " + s.name + (s.metavar.empty() ? "" : " " + s.metavar);
    if (left.size() < 26)
      left.resize(26, ' ');
    else
      left += "\n" + std::string(26, ' ');
    out << left << s.help << "\n";
  }
  out << "  --help                  show this help\n";
  return out.str();
}

double parse_number(const std::string& option, const std::string& text) {
  const auto value = parse_finite_double(text);
  if (!value) throw UsageError(option + " must be a number, got '" + text + "'");
  return *value;
}

long parse_whole_number(const std::string& option, const std::string& text, long low, long high) {
  const auto value = parse_long(text);
  if (!value || *value < low || *value > high)
    throw UsageError(option + ": must be a whole number from " + std::to_string(low) + " to " + std::to_string(high) +
                     ", got " + text);
  return *value;
}

}  // namespace cot::cli

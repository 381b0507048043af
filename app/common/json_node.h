#pragma once
// Strict reading of JSON input files. A JsonNode is a value together with
// where it sits, so every error names the file, the key path and the value:
//   scenarios/x.json: payload.mass: must be > 0, got -1

#include <Eigen/Core>
#include <cstdint>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace cot {

// `text` with its control characters (C0, DEL and C1) written as \xNN, so
// that a key, a value or a file name echoed in a message cannot drive the
// terminal it is printed on.
std::string printable(std::string_view text);

// Bad input: a file the user gave that cannot be used as it is. The message
// is stored printable().
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(printable(message)) {}
};

// Limits on every JSON file read (docs/scenario-format.md, "Limits").
inline constexpr std::uintmax_t kMaxJsonFileBytes = std::uintmax_t{2} << 30;  // 2 GiB
inline constexpr std::size_t kMaxJsonDepth = 64;                              // arrays and objects inside one another

// Parses `file` as JSON, exactly: a duplicate key in an object, a number
// beyond double range (1e999, -1e999, 400 digits) and nesting deeper than
// kMaxJsonDepth are errors naming the key path, as is a file that is not a
// regular file of at most kMaxJsonFileBytes.
// @throws InputError when unreadable or malformed.
nlohmann::json read_json_file(const std::string& file);

class JsonNode {
 public:
  // `value` and `file` must outlive the node and every node derived from it.
  JsonNode(const nlohmann::json& value, std::string path, const std::string& file);

  const nlohmann::json& value() const { return value_; }
  const std::string& path() const { return path_; }

  [[noreturn]] void fail(const std::string& problem) const;

  // Must be an object whose keys are all in `allowed`.
  void expect_object(std::initializer_list<const char*> allowed) const;
  void expect_object(const std::vector<std::string>& allowed) const;
  std::optional<JsonNode> find(const char* key) const;
  JsonNode at(const char* key) const;  // a missing key is an error

  std::size_t array_size() const;  // must be an array
  JsonNode element(std::size_t i) const;

  double number() const;  // finite
  double positive() const;
  double non_negative() const;
  double number_in(double min, double max) const;  // min <= x <= max; with min > 0, first positive()
  double positive_at_most(double max) const;       // 0 < x <= max
  Eigen::Vector3d vec3() const;
  Eigen::Vector3d positive_vec3() const;
  Eigen::Vector3d vec3_in(double min, double max) const;  // every element in [min, max]
  std::string string() const;
  bool boolean() const;

 private:
  std::string child_path(const std::string& key) const;

  const nlohmann::json& value_;
  std::string path_;
  const std::string& file_;
};

}  // namespace cot

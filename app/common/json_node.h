#pragma once
// Strict reading of JSON input files. A JsonNode is a value together with
// where it sits, so every error names the file, the key path and the value:
//   scenarios/x.json: payload.mass: must be > 0, got -1

#include <Eigen/Core>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>

namespace cot {

// Bad input: a file the user gave that cannot be used as it is.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Parses `file` as JSON. @throws InputError when unreadable or malformed.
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
  std::optional<JsonNode> find(const char* key) const;
  JsonNode at(const char* key) const;  // a missing key is an error

  std::size_t array_size() const;  // must be an array
  JsonNode element(std::size_t i) const;

  double number() const;  // finite
  double positive() const;
  double non_negative() const;
  Eigen::Vector3d vec3() const;
  Eigen::Vector3d positive_vec3() const;
  std::string string() const;
  bool boolean() const;

 private:
  std::string child_path(const std::string& key) const;

  const nlohmann::json& value_;
  std::string path_;
  const std::string& file_;
};

}  // namespace cot

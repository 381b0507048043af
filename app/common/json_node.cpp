#include "app/common/json_node.h"

#include <algorithm>
#include <cmath>
#include <fstream>

namespace cot {

using nlohmann::json;

namespace {

std::string shown(const json& value) {
  std::string text = value.dump();
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return text;
}

}  // namespace

json read_json_file(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file + ": cannot open file");
  try {
    return json::parse(in);
  } catch (const json::parse_error& e) {
    throw InputError(file + ": not valid JSON: " + e.what());
  } catch (const json::out_of_range& e) {
    // nlohmann rejects numbers beyond double range while parsing, before any
    // key path is known; its message quotes the number.
    throw InputError(file + ": not valid JSON: numbers must be finite: " + e.what());
  }
}

JsonNode::JsonNode(const json& value, std::string path, const std::string& file)
    : value_(value), path_(std::move(path)), file_(file) {}

void JsonNode::fail(const std::string& problem) const {
  throw InputError(file_ + ": " + (path_.empty() ? "(document)" : path_) + ": " + problem + ", got " + shown(value_));
}

void JsonNode::expect_object(std::initializer_list<const char*> allowed) const {
  if (!value_.is_object()) fail("must be an object");
  for (const auto& item : value_.items()) {
    if (std::none_of(allowed.begin(), allowed.end(), [&](const char* k) { return item.key() == k; })) {
      std::string list;
      for (const char* k : allowed) list += std::string(list.empty() ? "" : ", ") + k;
      throw InputError(file_ + ": " + child_path(item.key()) + ": unknown key (allowed here: " + list + ")");
    }
  }
}

std::optional<JsonNode> JsonNode::find(const char* key) const {
  if (!value_.is_object()) fail("must be an object");
  const auto it = value_.find(key);
  if (it == value_.end()) return std::nullopt;
  return JsonNode(*it, child_path(key), file_);
}

JsonNode JsonNode::at(const char* key) const {
  if (auto node = find(key)) return *node;
  throw InputError(file_ + ": " + child_path(key) + ": missing required key");
}

std::size_t JsonNode::array_size() const {
  if (!value_.is_array()) fail("must be an array");
  return value_.size();
}

JsonNode JsonNode::element(std::size_t i) const {
  return JsonNode(value_.at(i), path_ + "[" + std::to_string(i) + "]", file_);
}

double JsonNode::number() const {
  if (!value_.is_number()) fail("must be a number");
  const double x = value_.get<double>();
  if (!std::isfinite(x)) fail("must be a finite number");
  return x;
}

double JsonNode::positive() const {
  const double x = number();
  if (!(x > 0.0)) fail("must be > 0");
  return x;
}

double JsonNode::non_negative() const {
  const double x = number();
  if (x < 0.0) fail("must be >= 0");
  return x;
}

Eigen::Vector3d JsonNode::vec3() const {
  if (array_size() != 3) fail("must be an array of 3 numbers");
  return {element(0).number(), element(1).number(), element(2).number()};
}

Eigen::Vector3d JsonNode::positive_vec3() const {
  if (array_size() != 3) fail("must be an array of 3 numbers");
  return {element(0).positive(), element(1).positive(), element(2).positive()};
}

std::string JsonNode::string() const {
  if (!value_.is_string()) fail("must be a string");
  return value_.get<std::string>();
}

bool JsonNode::boolean() const {
  if (!value_.is_boolean()) fail("must be true or false");
  return value_.get<bool>();
}

std::string JsonNode::child_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

}  // namespace cot

#include "app/common/json_node.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <vector>

#include "app/common/input_file.h"
#include "app/common/number_text.h"

namespace cot {

using nlohmann::json;

namespace {

std::string shown(const json& value) {
  std::string text = value.dump();
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return text;
}

// Builds the document as nlohmann's own DOM parser does, but knows at every
// moment the key path of the value being read, so that what its parser lets
// pass (a repeated key: the last would win) or reports without a place (a
// number beyond double range) is an error naming where it is.
class StrictDocumentBuilder : public nlohmann::json_sax<json> {
 public:
  explicit StrictDocumentBuilder(const std::string& file) : file_(file) {}

  json& document() { return document_; }

  bool null() override { return add(nullptr); }
  bool boolean(bool value) override { return add(value); }
  bool number_integer(number_integer_t value) override { return add(value); }
  bool number_unsigned(number_unsigned_t value) override { return add(value); }
  // The lexer reports a non-finite number as a parse error (below), never here.
  bool number_float(number_float_t value, const string_t&) override { return add(value); }
  bool string(string_t& value) override { return add(std::move(value)); }
  bool binary(binary_t& value) override { return add(json::binary(std::move(value))); }

  bool start_object(std::size_t) override { return open(json::object()); }
  bool key(string_t& key) override {
    Level& level = levels_.back();
    const auto [slot, is_new] = level.container->get_ref<json::object_t&>().emplace(key, nullptr);
    level.key = std::move(key);
    if (!is_new) fail("duplicate key (it appears earlier in the same object)");
    level.slot = &slot->second;
    return true;
  }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(json::array()); }
  bool end_array() override { return close(); }

  bool parse_error(std::size_t, const std::string& last_token, const nlohmann::detail::exception& error) override {
    if (error.id == 406) fail("must be a number within double range (magnitude below 1.8e308), got " + last_token);
    throw InputError(file_ + ": not valid JSON: " + error.what());
  }

 private:
  struct Level {
    json* container;
    std::string key;       // in an object, the key of the value being read
    json* slot = nullptr;  // and where that value goes
  };

  bool add(json value) {
    if (levels_.empty()) {
      document_ = std::move(value);
      return true;
    }
    Level& level = levels_.back();
    if (level.container->is_object())
      *level.slot = std::move(value);
    else
      level.container->push_back(std::move(value));
    return true;
  }

  bool open(json empty) {
    if (levels_.size() == kMaxJsonDepth)
      fail("nested deeper than " + std::to_string(kMaxJsonDepth) + " arrays and objects");
    add(std::move(empty));
    json* opened = &document_;
    if (!levels_.empty()) {
      const Level& parent = levels_.back();
      opened = parent.container->is_object() ? parent.slot : &parent.container->back();
    }
    // Pointers stay valid: a container grows only while it is the innermost.
    levels_.push_back({opened, {}, nullptr});
    return true;
  }

  bool close() {
    levels_.pop_back();
    return true;
  }

  // The path of the value being read: for the innermost array, the index
  // it will get; for an outer one, the index of the array being read in it.
  [[noreturn]] void fail(const std::string& problem) const {
    std::string path;
    for (std::size_t i = 0; i < levels_.size(); ++i) {
      const json& container = *levels_[i].container;
      if (container.is_object()) {
        path += (path.empty() ? "" : ".") + levels_[i].key;
      } else {
        const std::size_t index = container.size() - (i + 1 < levels_.size() ? 1 : 0);
        path += "[" + std::to_string(index) + "]";
      }
    }
    throw InputError(file_ + ": " + (path.empty() ? "(document)" : path) + ": " + problem);
  }

  const std::string& file_;
  json document_;
  std::vector<Level> levels_;
};

}  // namespace

std::string printable(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto byte = static_cast<unsigned char>(text[i]);
    const auto next = i + 1 < text.size() ? static_cast<unsigned char>(text[i + 1]) : 0;
    // C1 controls U+0080..U+009F are the UTF-8 pairs C2 80..C2 9F.
    const bool c1 = byte == 0xC2 && next >= 0x80 && next <= 0x9F;
    if (byte >= 0x20 && byte != 0x7F && !c1) {
      out += text[i];
      continue;
    }
    const unsigned code = c1 ? next : byte;
    if (c1) ++i;
    static const char kHex[] = "0123456789abcdef";
    out += "\\x";
    out += kHex[code >> 4];
    out += kHex[code & 15];
  }
  return out;
}

json read_json_file(const std::string& file) {
  if (const auto problem = input_file_problem(file, kMaxJsonFileBytes)) throw InputError(file + ": " + *problem);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file + ": cannot open file");
  StrictDocumentBuilder builder(file);
  json::sax_parse(in, &builder);
  return std::move(builder.document());
}

JsonNode::JsonNode(const json& value, std::string path, const std::string& file)
    : value_(value), path_(std::move(path)), file_(file) {}

void JsonNode::fail(const std::string& problem) const {
  throw InputError(file_ + ": " + (path_.empty() ? "(document)" : path_) + ": " + problem + ", got " + shown(value_));
}

void JsonNode::expect_object(std::initializer_list<const char*> allowed) const {
  expect_object(std::vector<std::string>(allowed.begin(), allowed.end()));
}

void JsonNode::expect_object(const std::vector<std::string>& allowed) const {
  if (!value_.is_object()) fail("must be an object");
  for (const auto& item : value_.items()) {
    if (std::find(allowed.begin(), allowed.end(), item.key()) == allowed.end()) {
      std::string list;
      for (const auto& k : allowed) list += (list.empty() ? "" : ", ") + k;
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

double JsonNode::number_in(double min, double max) const {
  // A quantity that must be positive is first told so: "must be > 0, got -3".
  const double x = min > 0.0 ? positive() : number();
  if (!(x >= min && x <= max)) fail("must be in [" + short_number_text(min) + ", " + short_number_text(max) + "]");
  return x;
}

double JsonNode::positive_at_most(double max) const {
  const double x = positive();
  if (x > max) fail("must be <= " + short_number_text(max));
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

Eigen::Vector3d JsonNode::vec3_in(double min, double max) const {
  if (array_size() != 3) fail("must be an array of 3 numbers");
  return {element(0).number_in(min, max), element(1).number_in(min, max), element(2).number_in(min, max)};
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

#include "app/common/json_node.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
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
// number beyond double range) is an error naming where it is. The arrays
// that `stream` chooses are not built: each element is handed over once
// complete, and the array stays empty in the document.
class StrictDocumentBuilder : public nlohmann::json_sax<json> {
 public:
  // `kept_limit`: how many values the document may keep outside the
  // streamed arrays' elements (only with a stream).
  StrictDocumentBuilder(const std::string& file, ArrayStream* stream, std::size_t kept_limit)
      : file_(file), stream_(stream), kept_limit_(kept_limit) {}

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
    std::string key;              // in an object, the key of the value being read
    json* slot = nullptr;         // and where that value goes
    bool streamed = false;        // an array whose elements go to the stream
    std::size_t handed_over = 0;  // and how many have
  };

  bool add(json value) {
    if (stream_ && streamed_levels_ == 0 && ++kept_ > kept_limit_)
      fail("the file holds more than " + std::to_string(kept_limit_) +
           " values outside its streamed arrays, more than a file of its size is read with (docs/trajectory-format.md, "
           "\"Reading it\")");
    if (levels_.empty()) {
      document_ = std::move(value);
      return true;
    }
    Level& level = levels_.back();
    if (level.streamed)
      hand_over(std::move(value));
    else if (level.container->is_object())
      *level.slot = std::move(value);
    else
      level.container->push_back(std::move(value));
    return true;
  }

  bool open(json empty) {
    if (levels_.size() == kMaxJsonDepth)
      fail("nested deeper than " + std::to_string(kMaxJsonDepth) + " arrays and objects");
    // An element of a streamed array is built on its own, then handed over.
    if (!levels_.empty() && levels_.back().streamed) {
      element_ = std::move(empty);
      levels_.push_back({&element_, {}, nullptr});
      return true;
    }
    const bool array = empty.is_array();
    add(std::move(empty));
    json* opened = &document_;
    if (!levels_.empty()) {
      const Level& parent = levels_.back();
      opened = parent.container->is_object() ? parent.slot : &parent.container->back();
    }
    // Pointers stay valid: a container grows only while it is the innermost.
    levels_.push_back({opened, {}, nullptr});
    // The stream chooses among the arrays that are a key of a top-level key's object.
    if (stream_ && array && levels_.size() == 3 && levels_[0].container->is_object() &&
        levels_[1].container->is_object()) {
      levels_.back().streamed = stream_->streams(document_, levels_[0].key, levels_[1].key);
      streamed_levels_ += levels_.back().streamed;
    }
    return true;
  }

  bool close() {
    streamed_levels_ -= levels_.back().streamed;
    levels_.pop_back();
    // An element of a streamed array is complete.
    if (!levels_.empty() && levels_.back().streamed) hand_over(std::move(element_));
    return true;
  }

  void hand_over(json element) {
    Level& level = levels_.back();
    stream_->element(levels_[1].key, level.handed_over++, std::move(element));
  }

  // The path of the value being read: for the innermost array, the index
  // it will get; for an outer one, the index of the array being read in it.
  [[noreturn]] void fail(const std::string& problem) const {
    std::string path;
    for (std::size_t i = 0; i < levels_.size(); ++i) {
      const json& container = *levels_[i].container;
      if (container.is_object()) {
        path += (path.empty() ? "" : ".") + levels_[i].key;
      } else if (levels_[i].streamed) {
        path += "[" + std::to_string(levels_[i].handed_over) + "]";  // counted when complete
      } else {
        const std::size_t index = container.size() - (i + 1 < levels_.size() ? 1 : 0);
        path += "[" + std::to_string(index) + "]";
      }
    }
    throw InputError(file_ + ": " + (path.empty() ? "(document)" : path) + ": " + problem);
  }

  const std::string& file_;
  ArrayStream* stream_;
  json document_;
  json element_;  // the element of a streamed array being read
  std::vector<Level> levels_;
  std::size_t streamed_levels_ = 0;  // 1 while inside a streamed array
  std::size_t kept_ = 0;             // values the document keeps
  std::size_t kept_limit_;
};

}  // namespace

namespace {

// A streamed reading keeps at most max(kMinKeptValues, file bytes /
// kFileBytesPerKeptValue) values in the document, outside the streamed
// arrays' elements: a value kept costs 16 to 70 bytes (objects' keys the
// most), so a file whose bulk lies elsewhere (a 107 MB trajectory whose
// top-level `reference` held it took 15 bytes per byte) is refused, naming
// where the limit was reached, instead of built at that cost (this keeps it
// to about 3 bytes per byte). Numbers as cotransport writes them (about 9
// bytes each) stay within it unless more than a third of the file, and over
// 10⁶ values, is outside the streamed arrays (docs/trajectory-format.md,
// "Reading it").
constexpr std::size_t kMinKeptValues = 1'000'000;
constexpr std::uintmax_t kFileBytesPerKeptValue = 24;

json read_json(const std::string& file, ArrayStream* stream) {
  if (const auto problem = input_file_problem(file, kMaxJsonFileBytes)) throw InputError(file + ": " + *problem);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file + ": cannot open file");
  std::error_code error;
  const std::uintmax_t bytes = std::filesystem::file_size(file, error);
  const std::size_t kept_limit =
      std::max<std::size_t>(kMinKeptValues, static_cast<std::size_t>(bytes / kFileBytesPerKeptValue));
  StrictDocumentBuilder builder(file, stream, kept_limit);
  json::sax_parse(in, &builder);
  return std::move(builder.document());
}

}  // namespace

json read_json_file(const std::string& file) { return read_json(file, nullptr); }

json read_json_file(const std::string& file, ArrayStream& stream) { return read_json(file, &stream); }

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

std::uint64_t JsonNode::unsigned_integer() const {
  // The parser keeps a number written as digits as an integer, exactly.
  if (value_.is_number_unsigned()) return value_.get<std::uint64_t>();
  if (value_.is_number_integer() && value_.get<std::int64_t>() >= 0)
    return static_cast<std::uint64_t>(value_.get<std::int64_t>());
  // 2^53: beyond it a double no longer holds every whole number.
  constexpr double kExactDouble = 9007199254740992.0;
  const double x = number();
  if (!(x >= 0.0 && x == std::floor(x) && x <= kExactDouble))
    fail("must be a whole number from 0 to 18446744073709551615 (2^64 - 1), written as digits above 2^53");
  return static_cast<std::uint64_t>(x);
}

Eigen::Vector3d JsonNode::vec3() const {
  if (array_size() != 3) fail("must be an array of 3 numbers");
  return {element(0).number(), element(1).number(), element(2).number()};
}

Eigen::Vector3d JsonNode::positive_vec3() const {
  if (array_size() != 3) fail("must be an array of 3 numbers");
  return {element(0).positive(), element(1).positive(), element(2).positive()};
}

Eigen::Vector3d JsonNode::positive_vec3_at_most(double max) const {
  if (array_size() != 3) fail("must be an array of 3 numbers");
  return {element(0).positive_at_most(max), element(1).positive_at_most(max), element(2).positive_at_most(max)};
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

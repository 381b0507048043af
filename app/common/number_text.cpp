#include "app/common/number_text.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace cot {

namespace {

// std::sto* throw on no digits or overflow and accept a trailing remainder;
// the whole text must be used.
template <class Number, class Parse>
std::optional<Number> parse_whole(const std::string& text, Parse parse) {
  std::size_t used = 0;
  Number value{};
  try {
    value = parse(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (used == 0 || used != text.size()) return std::nullopt;
  return value;
}

}  // namespace

std::optional<double> parse_finite_double(const std::string& text) {
  const auto value =
      parse_whole<double>(text, [](const std::string& s, std::size_t* used) { return std::stod(s, used); });
  if (!value || !std::isfinite(*value)) return std::nullopt;
  return value;
}

std::optional<long> parse_long(const std::string& text) {
  return parse_whole<long>(text, [](const std::string& s, std::size_t* used) { return std::stol(s, used); });
}

std::string round_trip_number_text(double x) {
  char text[32];
  // Without a format, to_chars writes the shortest text that reads back as x.
  return std::string(text, std::to_chars(text, text + sizeof text, x).ptr);
}

std::string short_number_text(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", x);
  return text;
}

}  // namespace cot

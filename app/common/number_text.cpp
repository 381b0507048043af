#include "app/common/number_text.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace cot {

namespace {

bool is_digit(char c) { return c >= '0' && c <= '9'; }

// Whether `text` is a number as JSON writes it: an optional "-", digits
// without a leading zero, an optional fraction and exponent. std::sto*
// would take more (leading spaces, "+1", "01", "0x10", "inf"), and a value
// that reads as something other than what was meant is worse than one
// refused.
bool is_plain_number(const std::string& text, bool whole) {
  std::size_t i = 0;
  const auto digits = [&] {
    const std::size_t start = i;
    while (i < text.size() && is_digit(text[i])) ++i;
    return i - start;
  };
  if (i < text.size() && text[i] == '-') ++i;
  const std::size_t start = i;
  const std::size_t integer_digits = digits();
  if (integer_digits == 0 || (integer_digits > 1 && text[start] == '0')) return false;
  if (whole) return i == text.size();
  if (i < text.size() && text[i] == '.') {
    ++i;
    if (digits() == 0) return false;
  }
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    if (i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
    if (digits() == 0) return false;
  }
  return i == text.size();
}

// std::sto* throw on no digits or overflow; the whole text is checked first.
template <class Number, class Parse>
std::optional<Number> parse_plain(const std::string& text, bool whole, Parse parse) {
  if (!is_plain_number(text, whole)) return std::nullopt;
  try {
    return parse(text);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace

std::optional<double> parse_finite_double(const std::string& text) {
  const auto value = parse_plain<double>(text, false, [](const std::string& s) { return std::stod(s); });
  if (!value || !std::isfinite(*value)) return std::nullopt;
  return value;
}

std::optional<long> parse_long(const std::string& text) {
  return parse_plain<long>(text, true, [](const std::string& s) { return std::stol(s); });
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

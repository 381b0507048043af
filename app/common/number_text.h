#pragma once
// Numbers read from text that must be a number and nothing else: command-line
// values, OBJ indices. Callers word their own errors. And limits written for
// people in those errors.

#include <optional>
#include <string>

namespace cot {

// `text` as a finite double, or nullopt when it is not one in full ("3x", "", "inf").
std::optional<double> parse_finite_double(const std::string& text);
// `text` as a whole number, or nullopt when it is not one in full.
std::optional<long> parse_long(const std::string& text);

// `x` in at most six significant digits as people write limits: "1e+06", "0.002".
std::string short_number_text(double x);

}  // namespace cot

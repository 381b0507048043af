#pragma once
// Numbers read from text that must be a number and nothing else: command-line
// values, OBJ indices. Callers word their own errors. And numbers written:
// exactly, for files, or as limits for people in those errors.

#include <optional>
#include <string>

namespace cot {

// `text` as a finite double written as JSON writes numbers ("-0.5", "2e-3"),
// or nullopt for anything else: "3x", "", "inf", " 1", "+1", "01", "0x10", ".5".
std::optional<double> parse_finite_double(const std::string& text);
// `text` as a whole number in decimal digits with an optional "-" and no
// leading zero, or nullopt for anything else (" 1", "+1", "01", "0x10", "1.0").
std::optional<long> parse_long(const std::string& text);

// `x` in shortest round-trip form: the shortest text that reads back as the
// same double ("0.3", "0.30000000000000004", "1e-09", "-2", "inf", "nan").
std::string round_trip_number_text(double x);

// `x` in at most six significant digits as people write limits: "1e+06", "0.002".
std::string short_number_text(double x);

}  // namespace cot

#pragma once
// Option validators whose messages name the limit and the value given, in the words the interval errors use
// ("--rings: must be >= 1, got 0"), instead of CLI11's "Value 0 not in range 0.000000 to 1.79e308".

#include <CLI/CLI.hpp>

#include <cmath>
#include <sstream>
#include <string>

namespace evenmesh::cli {

namespace detail {
inline std::string number_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}
/// Parses the whole of `text` as a number; false for anything else ("1x", "", "nan").
inline bool parse_number(const std::string& text, double& v) {
  return CLI::detail::lexical_cast(text, v) && std::isfinite(v);
}
}  // namespace detail

/// Accepts numbers >= `min`.
inline CLI::Validator at_least(double min) {
  return CLI::Validator(
      [min](std::string& text) -> std::string {
        double v = 0;
        if (!detail::parse_number(text, v)) return "must be a finite number, got '" + text + "'";
        if (v < min) return "must be >= " + detail::number_text(min) + ", got " + text;
        return {};
      },
      ">=" + detail::number_text(min));
}

/// Accepts numbers > `min`.
inline CLI::Validator above(double min) {
  return CLI::Validator(
      [min](std::string& text) -> std::string {
        double v = 0;
        if (!detail::parse_number(text, v)) return "must be a finite number, got '" + text + "'";
        if (v <= min) return "must be > " + detail::number_text(min) + ", got " + text;
        return {};
      },
      ">" + detail::number_text(min));
}

/// Accepts numbers in [lo, hi]; `why`, when given, says where the upper limit comes from.
inline CLI::Validator between(double lo, double hi, const std::string& why = {}) {
  return CLI::Validator(
      [lo, hi, why](std::string& text) -> std::string {
        double v = 0;
        if (!detail::parse_number(text, v)) return "must be a finite number, got '" + text + "'";
        if (v < lo || v > hi) {
          std::string m =
              "must be between " + detail::number_text(lo) + " and " + detail::number_text(hi) + ", got " + text;
          if (!why.empty()) m += " (" + why + ")";
          return m;
        }
        return {};
      },
      "in [" + detail::number_text(lo) + ", " + detail::number_text(hi) + "]");
}

}  // namespace evenmesh::cli

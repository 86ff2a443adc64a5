// Checks of numeric options whose messages a user can read. CLI11's own
// range checks print the type's whole range (a 300-digit number for a
// double), and its unsigned conversion takes "-1" as 2^64 - 1, so that
// `--seed -1` and `--seed 18446744073709551615` gave the same frames.
#pragma once

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <string>

#include <CLI/CLI.hpp>

#include "tools/limits.h"

namespace ldy::tools {

// A whole number, written in decimal digits (no sign, no exponent), from lo to hi.
inline CLI::Validator whole_number(uint64_t lo, uint64_t hi) {
  const std::string range = std::to_string(lo) + " to " + std::to_string(hi);
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        const bool digits = !text.empty() && text.size() <= 20 && text.find_first_not_of("0123456789") == std::string::npos;
        if (digits) {
          errno = 0;
          char* end = nullptr;
          const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
          if (errno == 0 && *end == '\0' && v >= lo && v <= hi) return "";
        }
        return "'" + text + "' is not a whole number from " + range;
      },
      "INT in [" + range + "]");
}

}  // namespace ldy::tools

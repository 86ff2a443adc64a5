#include "annotations/seed_json.h"

#include <cerrno>
#include <cstdlib>
#include <stdexcept>

namespace ldy::annotations {

uint64_t seed_from_json(const nlohmann::json& value, const std::string& where) {
  if (value.is_number_unsigned()) return value.get<uint64_t>();
  if (value.is_number_integer() && value.get<int64_t>() >= 0) return uint64_t(value.get<int64_t>());
  if (value.is_string()) {
    const std::string text = value.get<std::string>();
    const bool digits = !text.empty() && text.size() <= 20 && text.find_first_not_of("0123456789") == std::string::npos;
    if (digits) {
      errno = 0;
      char* end = nullptr;
      const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
      if (errno == 0 && *end == '\0') return uint64_t(v);
    }
  }
  throw std::runtime_error(where + ": expected a seed (an integer from 0 to 18446744073709551615, as a string), got " +
                           value.dump());
}

}  // namespace ldy::annotations

// Seeds in JSON files. A seed is a 64-bit unsigned integer, and readers that
// hold numbers as doubles (JavaScript's JSON.parse, jq) round any above 2^53,
// so ldy writes seeds as decimal strings. Readers take both forms, so files
// written before seeds became strings still load.
#pragma once

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

namespace ldy::annotations {

inline nlohmann::json seed_to_json(uint64_t seed) { return std::to_string(seed); }

// Throws std::runtime_error naming `where` when the value is neither a
// non-negative integer nor a decimal string of one that fits 64 bits.
uint64_t seed_from_json(const nlohmann::json& value, const std::string& where);

}  // namespace ldy::annotations

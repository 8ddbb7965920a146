#pragma once
// Strict reads of numbers from JSON we do not trust (model file headers, Keras configs).
// nlohmann's get<int>() and get<float>() static_cast whatever number the field holds: a float
// such as 1e129 into an int, or 1e300 into a float, is undefined behaviour (UBSan
// float-cast-overflow; found by fuzz_model_file with a new seed). These refuse it instead.
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>

namespace intentguide::intent::detail {

/// The value of a JSON integer in [lo, hi]; nullopt for anything else (a float, a string, out of range).
template <class Json>
[[nodiscard]] std::optional<std::int64_t> integerIn(const Json& v, std::int64_t lo, std::int64_t hi) {
  std::int64_t x = 0;
  if (v.is_number_unsigned()) {
    const auto u = v.template get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) return std::nullopt;
    x = static_cast<std::int64_t>(u);
  } else if (v.is_number_integer()) {
    x = v.template get<std::int64_t>();
  } else {
    return std::nullopt;
  }
  if (x < lo || x > hi) return std::nullopt;
  return x;
}

/// The value of a finite JSON number that a float can hold; nullopt for anything else.
template <class Json>
[[nodiscard]] std::optional<float> finiteFloat(const Json& v) {
  if (!v.is_number()) return std::nullopt;
  const double d = v.template get<double>();
  if (!std::isfinite(d) || std::abs(d) > static_cast<double>(std::numeric_limits<float>::max())) return std::nullopt;
  return static_cast<float>(d);
}

}  // namespace intentguide::intent::detail

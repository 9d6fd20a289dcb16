// Domain enum <-> wire enum, by one table per enum instead of two switches.
#pragma once

#include <cstddef>
#include <optional>

namespace palletplan {

template <typename D, typename W>
struct EnumPair {
  D domain;
  W wire;
};

// The wire value of `d`, or `fallback` when the table lacks it.
template <typename D, typename W, size_t N>
constexpr W ToWire(const EnumPair<D, W> (&table)[N], D d, W fallback) {
  for (const auto& p : table)
    if (p.domain == d) return p.wire;
  return fallback;
}

// The domain value of wire number `w`, or nullopt for one the table lacks.
template <typename D, typename W, size_t N>
constexpr std::optional<D> FromWire(const EnumPair<D, W> (&table)[N], int w) {
  for (const auto& p : table)
    if (static_cast<int>(p.wire) == w) return p.domain;
  return std::nullopt;
}

}  // namespace palletplan

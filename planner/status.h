// Small helpers for absl::Status, which crosses every module boundary of
// palletplan (abseil 20220623 has no RETURN_IF_ERROR of its own).
#pragma once

#include "absl/status/status.h"
#include "absl/status/statusor.h"

#define PALLETPLAN_CONCAT_INNER(a, b) a##b
#define PALLETPLAN_CONCAT(a, b) PALLETPLAN_CONCAT_INNER(a, b)

// Returns from the enclosing function with the status of `expr` if it is not OK.
#define RETURN_IF_ERROR(expr)                  \
  do {                                         \
    const absl::Status _status = (expr);       \
    if (!_status.ok()) return _status;         \
  } while (false)

// `ASSIGN_OR_RETURN(auto x, MakeX());` assigns the value of a StatusOr or
// returns its error.
#define ASSIGN_OR_RETURN(lhs, expr) \
  ASSIGN_OR_RETURN_IMPL(PALLETPLAN_CONCAT(_status_or_, __LINE__), lhs, expr)
#define ASSIGN_OR_RETURN_IMPL(tmp, lhs, expr) \
  auto tmp = (expr);                          \
  if (!tmp.ok()) return tmp.status();         \
  lhs = std::move(tmp).value()

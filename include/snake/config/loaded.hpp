#pragma once

#include <optional>

#include "snake/core/diagnostic.hpp"

namespace snake {

/// What a loader produced: the value when the file had no problem, and every problem found.
template <class T>
struct Loaded {
  std::optional<T> value;
  Diagnostics diagnostics;

  bool ok() const { return value.has_value() && diagnostics.empty(); }
};

}  // namespace snake

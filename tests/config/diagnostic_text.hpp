#pragma once

// What the config tests share: editing a good file into a bad one, and diagnostics as the text
// an operator reads.

#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "snake/config/loaded.hpp"
#include "snake/core/diagnostic.hpp"

namespace snake::testing {

using Errors = std::vector<std::string>;

/// `base` with the first occurrence of `from` replaced by `to`.
inline std::string edit(const std::string& base, const std::string& from, const std::string& to) {
  const auto at = base.find(from);
  REQUIRE(at != std::string::npos);
  std::string out = base;
  out.replace(at, from.size(), to);
  return out;
}

/// Each diagnostic formatted as `path:line:col: error: ...`.
inline Errors messages(const Diagnostics& diags) {
  Errors out;
  for (const Diagnostic& d : diags) out.push_back(format_diagnostic(d));
  return out;
}

/// The diagnostics of a load that must have failed.
template <class T>
Errors errors_of(const Loaded<T>& loaded) {
  CHECK_FALSE(loaded.value.has_value());
  return messages(loaded.diagnostics);
}

}  // namespace snake::testing

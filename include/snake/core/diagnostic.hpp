#pragma once

#include <string>
#include <vector>

namespace snake {

/// One problem found in an input file, located like a compiler error.
struct Diagnostic {
  std::string path;
  int line = 0;    ///< 1-based; 0 when the problem concerns the whole file
  int column = 0;  ///< 1-based; 0 when unknown
  std::string message;
};

/// `path:line:col: error: message` (line and column left out when unknown).
std::string format_diagnostic(const Diagnostic& d);

using Diagnostics = std::vector<Diagnostic>;

}  // namespace snake

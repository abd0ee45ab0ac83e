// Diagnostics as a compiler prints them: path:line:col: error: message.
#include "snake/core/diagnostic.hpp"

namespace snake {

std::string format_diagnostic(const Diagnostic& d) {
  std::string out = d.path;
  if (d.line > 0) {
    out += ':' + std::to_string(d.line);
    if (d.column > 0) out += ':' + std::to_string(d.column);
  }
  out += ": error: ";
  out += d.message;
  return out;
}

}  // namespace snake

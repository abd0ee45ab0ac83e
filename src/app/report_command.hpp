// --report: a recording turned into its HTML run report.
#pragma once

#include "options.hpp"

namespace snake::app {

/// --report FILE.csv --out FILE.html (or "-" for standard output): reads the recording (and its
/// sidecar), writes the page, says where and how large. 2 for a recording that does not read
/// (its file:line:col) or an --out that is the recording itself, 1 when the page cannot be
/// written, 0 otherwise.
int run_report(const Options& o);

}  // namespace snake::app

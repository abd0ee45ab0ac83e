// --report: read a recording, write its run report, say where it went.
#include "report_command.hpp"

#include <fmt/core.h>

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "snake/replay/recording.hpp"
#include "snake/report/run_report.hpp"

namespace snake::app {
namespace {

/// The reader's "FILE:LINE:COL: what" as the loaders print theirs: "FILE:LINE:COL: error: what".
std::string as_diagnostic(const std::string& path, const std::string& error) {
  if (error.compare(0, path.size(), path) != 0) return "snake-console: error: " + error;
  std::size_t i = path.size();
  for (int part = 0; part < 2 && i + 1 < error.size() && error[i] == ':' &&
                     std::isdigit(static_cast<unsigned char>(error[i + 1]));
       ++part) {
    ++i;
    while (i < error.size() && std::isdigit(static_cast<unsigned char>(error[i]))) ++i;
  }
  if (error.compare(i, 2, ": ") != 0) return "snake-console: error: " + error;
  return error.substr(0, i) + ": error: " + error.substr(i + 2);
}

/// Whether writing `out` would replace `file` (the same path, or a link to the same file).
bool same_file(const std::string& out, const std::string& file) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::equivalent(out, file, ec)) return true;
  const fs::path a = fs::weakly_canonical(out, ec);
  if (ec) return false;
  const fs::path b = fs::weakly_canonical(file, ec);
  return !ec && a == b;
}

std::string size_text(std::size_t bytes) {
  if (bytes < 10 * 1024) return fmt::format("{} bytes", bytes);
  if (bytes < 10 * 1024 * 1024) return fmt::format("{} KB", (bytes + 512) / 1024);
  return fmt::format("{:.1f} MB", static_cast<double>(bytes) / (1024.0 * 1024.0));
}

}  // namespace

int run_report(const Options& o) {
  const std::string& in = *o.report;
  const std::string& out = *o.out;
  const bool to_stdout = out == "-";
  if (!to_stdout && (same_file(out, in) || same_file(out, in + ".json"))) {
    fmt::print(stderr,
               "snake-console: error: --out {} is the recording (or its sidecar): not "
               "overwritten\n",
               out);
    return 2;
  }
  std::string error;
  const std::optional<Recording> recording = read_recording(in, error);
  if (!recording) {
    fmt::print(stderr, "{}\n", as_diagnostic(in, error));
    return 2;
  }
  ReportOptions options;
  options.generator = std::string("snake-console ") + SNAKE_VERSION;
  const std::string html = run_report_html(*recording, options);
  if (to_stdout) {
    if (std::fwrite(html.data(), 1, html.size(), stdout) != html.size() || std::fflush(stdout)) {
      fmt::print(stderr, "snake-console: error: cannot write the report to standard output\n");
      return 1;
    }
  } else {
    std::ofstream file(out, std::ios::binary | std::ios::trunc);
    file << html;
    file.close();
    if (!file) {
      fmt::print(stderr, "snake-console: error: cannot write {}\n", out);
      return 1;
    }
  }
  // Standard output carries the page with "--out -": the summary goes to the error stream then.
  std::FILE* said = to_stdout ? stderr : stdout;
  fmt::print(said, "report: {} ({}): {:.2f} s, {} rows, {} modules, {} events{}\n",
             to_stdout ? "standard output" : out, size_text(html.size()),
             recording->end_s() - recording->start_s(), recording->rows.size(), recording->modules,
             recording->events.size(), recording->flight_reason.empty() ? "" : ", a flight record");
  for (const std::string& note : recording->notes) fmt::print(said, "  note: {}\n", note);
  return 0;
}

}  // namespace snake::app

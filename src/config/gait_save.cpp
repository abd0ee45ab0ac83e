// Saves gait and sequence files into the gait folder: written atomically, proved to load first.
#include <fcntl.h>
#include <stdio.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <optional>
#include <stdexcept>

#include "snake/config/gait_loader.hpp"
#include "snake/config/gait_writer.hpp"
#include "snake/config/sequence_writer.hpp"
#include "toml_reader.hpp"

namespace snake {
namespace {

namespace fs = std::filesystem;

constexpr std::string_view kTunedSuffix = "_tuned";

SaveGaitOutcome outcome(SaveGaitOutcome::Status status, std::string path, std::string message) {
  SaveGaitOutcome out;
  out.status = status;
  out.path = std::move(path);
  out.message = std::move(message);
  return out;
}

SaveGaitOutcome failed(std::string path, std::string message) {
  return outcome(SaveGaitOutcome::Status::Failed, std::move(path), std::move(message));
}

SaveGaitOutcome exists(const std::string& path) {
  return outcome(SaveGaitOutcome::Status::Exists, path,
                 path + " exists; save again to overwrite it");
}

std::string first_problem(const Diagnostics& diags) {
  return diags.empty() ? std::string("it does not load") : format_diagnostic(diags.front());
}

std::string today_utc() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[16];
  std::strftime(buf, sizeof buf, "%Y-%m-%d", &tm);
  return buf;
}

/// Writes all of `text` to `fd` and flushes it to the disk; an error message, or nothing.
std::optional<std::string> write_all(int fd, std::string_view text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return std::strerror(errno);
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) return std::strerror(errno);
  return std::nullopt;
}

/// Another file of `folder` (not `target`) whose gait or sequence is named `name`, if any: the
/// folder loader refuses two of one name, so saving would stop the whole folder from loading.
std::optional<std::string> name_taken(const fs::path& folder, const fs::path& target,
                                      const std::string& name, std::size_t module_count = 16) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    if (!entry.is_regular_file() || entry.path().extension() != ".toml") continue;
    if (fs::equivalent(entry.path(), target, ec)) continue;
    const Loaded<GaitSpec> g = load_gait_file(entry.path().string());
    if (g.value && g.value->name == name) return entry.path().string();
    const Loaded<SequenceSpec> q = load_sequence_file(entry.path().string(), module_count);
    if (q.value && q.value->name == name) return entry.path().string();
  }
  return std::nullopt;
}

enum class Placed { Yes, Exists, Failed };

/// Renames `temp` to `target`, atomically. Without `overwrite` an existing target is never
/// replaced, even one that appeared after the caller looked: RENAME_NOREPLACE, or a hard link
/// (which fails on an existing name) where the file system has no RENAME_NOREPLACE.
Placed place(const std::string& temp, const std::string& target, bool overwrite) {
  if (overwrite) return ::rename(temp.c_str(), target.c_str()) == 0 ? Placed::Yes : Placed::Failed;
  if (::renameat2(AT_FDCWD, temp.c_str(), AT_FDCWD, target.c_str(), RENAME_NOREPLACE) == 0) {
    return Placed::Yes;
  }
  if (errno == EEXIST) return Placed::Exists;
  if (errno != EINVAL && errno != ENOSYS && errno != ENOTSUP) return Placed::Failed;
  if (::link(temp.c_str(), target.c_str()) != 0) {
    return errno == EEXIST ? Placed::Exists : Placed::Failed;
  }
  ::unlink(temp.c_str());
  return Placed::Yes;
}

/// Makes a rename durable (best effort: a failure here loses nothing already written).
void sync_folder(const fs::path& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

/// Writes `text` to `target` in `folder` atomically: to a temporary file beside it (whose name
/// does not end in .toml, so a crash before the rename leaves nothing the folder loader reads),
/// proved to load by `prove` (its diagnostics of the file on the disk, empty when it loads),
/// then renamed into place (never over an existing file unless `overwrite`). Nothing when it is
/// in place, else the outcome to report.
template <class Prove>
std::optional<SaveGaitOutcome> write_proved(const fs::path& folder, const std::string& target,
                                            std::string_view text, mode_t mode, bool overwrite,
                                            Prove prove) {
  std::string hidden(".");  // built by appends: g++ 12 warns (-Wrestrict) on "." + string
  hidden.append(fs::path(target).filename().string()).append(".XXXXXX");
  std::string temp = (folder / hidden).string();
  const int fd = ::mkostemp(temp.data(), O_CLOEXEC);
  if (fd < 0) {
    return failed(target, "cannot write in " + folder.string() + ": " + std::strerror(errno));
  }
  auto discard = [&](std::string message) {
    ::unlink(temp.c_str());
    return failed(target, std::move(message));
  };
  const std::optional<std::string> write_error = write_all(fd, text);
  ::fchmod(fd, mode);  // mkostemp makes the file 0600
  const bool closed = ::close(fd) == 0;
  if (write_error) return discard("cannot write " + temp + ": " + *write_error);
  if (!closed) return discard("cannot write " + temp + ": " + std::strerror(errno));
  // What is on the disk is what gets proved, not the text in memory.
  const Diagnostics proof = prove(temp);
  if (!proof.empty()) {
    return discard("not saved: the written file does not load: " + first_problem(proof));
  }
  switch (place(temp, target, overwrite)) {
    case Placed::Yes:
      break;
    case Placed::Exists:
      ::unlink(temp.c_str());
      return exists(target);
    case Placed::Failed:
      return discard("cannot rename into " + target + ": " + std::strerror(errno));
  }
  sync_folder(folder);
  return std::nullopt;
}

}  // namespace

std::string tuned_gait_name(std::string_view name) {
  std::string base(name);
  if (base.ends_with(kTunedSuffix)) return base;
  return base + std::string(kTunedSuffix);
}

SaveGaitOutcome save_tuned_gait(const GaitSpec& original, std::span<const std::string> param_paths,
                                std::span<const double> values, bool overwrite,
                                const std::string& into_folder) {
  if (original.source_path.empty()) return failed("", "gait '" + original.name + "' has no file");
  const fs::path source(original.source_path);
  const fs::path folder = !into_folder.empty()           ? fs::path(into_folder)
                          : source.parent_path().empty() ? fs::path(".")
                                                         : source.parent_path();
  const std::string new_name = tuned_gait_name(original.name);
  // The file is named like the other gait files but with '-': "sidewinding-tuned.toml".
  const std::string base = new_name.substr(0, new_name.size() - kTunedSuffix.size());
  const std::string target = (folder / (base + "-tuned.toml")).string();

  std::error_code ec;
  if (!overwrite && fs::exists(fs::symlink_status(target, ec))) return exists(target);
  Diagnostics diags;
  const std::optional<std::string> text = config::read_text_file(original.source_path, diags);
  if (!text) return failed(target, "cannot read " + first_problem(diags));
  const GaitRewrite rewrite =
      rewrite_gait_text(*text, original.source_path, param_paths, values, new_name,
                        "tuned from " + source.filename().string() + " on " + today_utc());
  if (!rewrite.ok()) return failed(target, "not saved: " + rewrite.error);
  if (auto other = name_taken(folder, target, new_name)) {
    return failed(target, "not saved: the gait name '" + new_name + "' is already used by " +
                              *other + " (rename or remove that file)");
  }

  struct stat st {};
  const mode_t mode = ::stat(original.source_path.c_str(), &st) == 0 ? st.st_mode & 0666 : 0644;
  if (std::optional<SaveGaitOutcome> problem =
          write_proved(folder, target, rewrite.text, mode, overwrite,
                       [](const std::string& path) { return load_gait_file(path).diagnostics; })) {
    return *problem;
  }
  sync_folder(folder);
  const std::size_t n = rewrite.changes.size();
  SaveGaitOutcome out =
      outcome(SaveGaitOutcome::Status::Saved, target,
              "saved gait '" + new_name + "' to " + target + " (" +
                  (n == 0 ? std::string("no parameter changed")
                          : std::to_string(n) + (n == 1 ? " change" : " changes")) +
                  " from " + source.filename().string() + ")");
  out.changes = rewrite.changes;
  return out;
}

SaveGaitOutcome save_sequence_file(const SequenceSpec& spec, const std::string& folder_path,
                                   bool overwrite, std::string_view original_text) {
  if (!config::is_identifier(spec.name)) {
    return failed("", "not saved: '" + spec.name + "' is not a name (letters, digits, _)");
  }
  const fs::path folder = folder_path.empty() ? fs::path(".") : fs::path(folder_path);
  const std::string target = (folder / (spec.name + ".toml")).string();
  std::error_code ec;
  if (!overwrite && fs::exists(fs::symlink_status(target, ec))) return exists(target);
  // Saving over an earlier save keeps the operator's notes in it (its comments).
  std::optional<std::string> earlier;
  if (original_text.empty() && fs::is_regular_file(target, ec)) {
    Diagnostics ignored;
    earlier = config::read_text_file(target, ignored);
    if (earlier) original_text = *earlier;
  }
  std::string text;
  try {
    text =
        original_text.empty() ? sequence_file_text(spec) : sequence_file_text(spec, original_text);
  } catch (const std::invalid_argument& e) {
    return failed(target, std::string("not saved: ") + e.what());
  }
  if (auto other = name_taken(folder, target, spec.name, spec.module_count)) {
    return failed(target, "not saved: the name '" + spec.name + "' is already used by " + *other +
                              " (choose another)");
  }
  const std::size_t modules = spec.module_count;
  if (std::optional<SaveGaitOutcome> problem =
          write_proved(folder, target, text, 0644, overwrite, [modules](const std::string& path) {
            return load_sequence_file(path, modules).diagnostics;
          })) {
    return *problem;
  }
  std::size_t keyframes = 0;
  for (const SequencePhase& p : spec.phases) keyframes += p.keyframes.size();
  return outcome(SaveGaitOutcome::Status::Saved, target,
                 "saved sequence '" + spec.name + "' to " + target + " (" +
                     std::to_string(keyframes) + " keyframes)");
}

}  // namespace snake

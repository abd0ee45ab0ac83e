// Saves a tuned gait beside its original: written atomically and proved to load first.
#include <fcntl.h>
#include <stdio.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <optional>

#include "snake/config/gait_loader.hpp"
#include "snake/config/gait_writer.hpp"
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

/// Another gait file of `folder` (not `target`) whose gait is named `name`, if any: the folder
/// loader refuses two gaits of one name, so saving would stop the whole folder from loading.
std::optional<std::string> name_taken(const fs::path& folder, const fs::path& target,
                                      const std::string& name) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    if (!entry.is_regular_file() || entry.path().extension() != ".toml") continue;
    if (fs::equivalent(entry.path(), target, ec)) continue;
    const Loaded<GaitSpec> g = load_gait_file(entry.path().string());
    if (g.value && g.value->name == name) return entry.path().string();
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

}  // namespace

std::string tuned_gait_name(std::string_view name) {
  std::string base(name);
  if (base.ends_with(kTunedSuffix)) return base;
  return base + std::string(kTunedSuffix);
}

SaveGaitOutcome save_tuned_gait(const GaitSpec& original, std::span<const std::string> param_paths,
                                std::span<const double> values, bool overwrite) {
  if (original.source_path.empty()) return failed("", "gait '" + original.name + "' has no file");
  const fs::path source(original.source_path);
  const fs::path folder = source.parent_path().empty() ? fs::path(".") : source.parent_path();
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

  // A temporary file beside the target (so the rename is atomic) whose name does not end in
  // .toml, so a crash before the rename leaves nothing the gait folder loader would read.
  std::string temp = (folder / ("." + base + "-tuned.toml.XXXXXX")).string();
  const int fd = ::mkostemp(temp.data(), O_CLOEXEC);
  if (fd < 0) {
    return failed(target, "cannot write in " + folder.string() + ": " + std::strerror(errno));
  }
  auto discard = [&](std::string message) {
    ::unlink(temp.c_str());
    return failed(target, std::move(message));
  };
  const std::optional<std::string> write_error = write_all(fd, rewrite.text);
  // mkostemp makes the file 0600; a gait file is as readable as the original.
  struct stat st {};
  const mode_t mode = ::stat(original.source_path.c_str(), &st) == 0 ? st.st_mode & 0666 : 0644;
  ::fchmod(fd, mode);
  const bool closed = ::close(fd) == 0;
  if (write_error) return discard("cannot write " + temp + ": " + *write_error);
  if (!closed) return discard("cannot write " + temp + ": " + std::strerror(errno));
  // What is on the disk is what gets proved, not the text in memory.
  const Loaded<GaitSpec> proof = load_gait_file(temp);
  if (!proof.ok()) {
    return discard("not saved: the written file does not load: " +
                   first_problem(proof.diagnostics));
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

}  // namespace snake

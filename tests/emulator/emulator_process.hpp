#pragma once

// Runs snake-servo-sim as a child process for the emulator tests and the bus benchmark: a unique
// link under a fresh temporary folder, its output captured in files there, stopped with SIGTERM
// when the object goes. Header-only and free of Catch, so the benchmark can use it too.

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

namespace snake::testing {

class EmulatorProcess {
 public:
  /// Starts `binary --link DIR/link args...` and waits up to `wait_s` seconds for the link to
  /// appear. ok() says whether it did; error() says why not.
  EmulatorProcess(const std::string& binary, const std::vector<std::string>& args,
                  double wait_s = 5.0) {
    std::string tmpl = (std::filesystem::temp_directory_path() / "snake-sim-XXXXXX").string();
    if (::mkdtemp(tmpl.data()) == nullptr) {
      error_ = "mkdtemp failed";
      return;
    }
    dir_ = tmpl;
    link_ = dir_ + "/link";
    const std::string out = dir_ + "/stdout", err = dir_ + "/stderr";

    // Everything the child needs is built before fork: after it only exec-safe calls.
    std::vector<std::string> words{binary, "--link", link_};
    words.insert(words.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);

    pid_ = ::fork();
    if (pid_ < 0) {
      error_ = "fork failed";
      return;
    }
    if (pid_ == 0) {
      const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (o >= 0) ::dup2(o, STDOUT_FILENO);
      if (e >= 0) ::dup2(e, STDERR_FILENO);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
    while (std::chrono::steady_clock::now() < give_up) {
      if (link_exists()) return;
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        exit_status_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        error_ =
            "the emulator exited with status " + std::to_string(exit_status_) + ": " + errors();
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    error_ = "no link at " + link_ + " after " + std::to_string(wait_s) + " s: " + errors();
  }

  ~EmulatorProcess() {
    stop();
    if (!dir_.empty()) {
      std::error_code ec;
      std::filesystem::remove_all(dir_, ec);
    }
  }
  EmulatorProcess(const EmulatorProcess&) = delete;
  EmulatorProcess& operator=(const EmulatorProcess&) = delete;

  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  const std::string& link() const { return link_; }
  const std::string& dir() const { return dir_; }
  bool link_exists() const {
    struct stat st {};
    return !link_.empty() && ::lstat(link_.c_str(), &st) == 0;
  }
  /// The link's target, or "" when there is none.
  std::string link_target() const {
    std::error_code ec;
    const auto target = std::filesystem::read_symlink(link_, ec);
    return ec ? std::string() : target.string();
  }

  /// What the emulator printed so far.
  std::string output() const { return slurp(dir_ + "/stdout"); }
  std::string errors() const { return slurp(dir_ + "/stderr"); }

  /// Waits up to `wait_s` for `text` in the emulator's output.
  bool wait_for_output(const std::string& text, double wait_s = 5.0) const {
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
    while (std::chrono::steady_clock::now() < give_up) {
      if (output().find(text) != std::string::npos) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
  }

  /// SIGTERM, then waits for it; returns its exit status (-1 when a signal ended it, or when it
  /// was not running). Idempotent.
  int stop() {
    if (pid_ > 0) {
      ::kill(pid_, SIGTERM);
      int status = 0;
      while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
      }
      exit_status_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      pid_ = -1;
    }
    return exit_status_;
  }

 private:
  static std::string slurp(const std::string& path) {
    std::ifstream in(path);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }

  pid_t pid_ = -1;
  int exit_status_ = -1;
  std::string dir_;
  std::string link_;
  std::string error_;
};

}  // namespace snake::testing

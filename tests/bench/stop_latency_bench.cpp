// Stop latency end to end: the real snake-console on a pseudo-terminal of its own (no tmux),
// driving snake-servo-sim on another; the stop key is written to the console's terminal at
// random moments while a gait runs, and the latency is the time from that write to the first
// frozen SYNC_WRITE the emulator receives (its --log-sync-writes log: receive times on
// CLOCK_MONOTONIC, the same clock as here, with the goals). Frozen: the goals every later
// SYNC_WRITE of that stop repeats (the stop policy "hold" of robots/snake16.toml).
//
// At high rates a frame of the running gait can repeat the previous one (a joint moves less than
// a goal tick in a millisecond); if that happens right before the freeze the latency reads one
// frame short.
//
// Each trial: start (s) and wait for the goals to move, wait a random 0.3-0.8 s, write the stop
// key (space), wait 0.4 s, clear the latch (c). A trial counts only when the gait was moving
// just before the key.
//
// Usage: stop_latency_bench [TRIALS [RATE_HZ@BAUD...]]   (default: 30 100@1000000)
// Prints one table row per RATE@BAUD; wall-clock numbers: run on an otherwise idle machine.

#include <fcntl.h>
#include <signal.h>
#include <sys/ioctl.h>
#include <sys/wait.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../emulator/emulator_process.hpp"

namespace {

using namespace std::chrono_literals;

std::int64_t monotonic_ns() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

/// One SYNC_WRITE of goals as the emulator received it.
struct Frame {
  std::int64_t ns = 0;
  std::vector<std::int32_t> goals;
};

/// Reads the emulator's SYNC_WRITE log as it grows.
class LogTail {
 public:
  explicit LogTail(const std::string& path) : path_(path) {}
  ~LogTail() {
    if (fd_ >= 0) ::close(fd_);
  }
  /// Takes the complete lines written since the last call.
  void poll() {
    if (fd_ < 0) fd_ = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) return;
    std::array<char, 65536> buf{};
    for (;;) {
      const ssize_t n = ::read(fd_, buf.data(), buf.size());
      if (n <= 0) break;
      partial_.append(buf.data(), static_cast<std::size_t>(n));
    }
    std::size_t start = 0;
    for (std::size_t nl; (nl = partial_.find('\n', start)) != std::string::npos; start = nl + 1) {
      std::istringstream line(partial_.substr(start, nl - start));
      Frame f;
      line >> f.ns;
      for (std::int32_t g; line >> g;) f.goals.push_back(g);
      frames_.push_back(std::move(f));
    }
    partial_.erase(0, start);
  }
  const std::vector<Frame>& frames() const { return frames_; }

 private:
  std::string path_;
  int fd_ = -1;
  std::string partial_;
  std::vector<Frame> frames_;
};

/// snake-console with a pseudo-terminal as its terminal; the output is read and dropped.
class ConsoleOnPty {
 public:
  /// Runs in `dir`: the console writes a flight-recorder file into its folder at every stop.
  ConsoleOnPty(const std::vector<std::string>& args, const std::string& dir) {
    const std::string stderr_path = dir + "/console.stderr";
    master_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
    if (master_ < 0 || ::grantpt(master_) != 0 || ::unlockpt(master_) != 0) return;
    const char* slave = ::ptsname(master_);
    if (slave == nullptr) return;
    const std::string slave_path = slave;
    winsize size{};
    size.ws_col = 120;
    size.ws_row = 40;
    ::ioctl(master_, TIOCSWINSZ, &size);
    std::vector<std::string> words = args;
    std::vector<char*> argv;
    for (std::string& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    // Flight records (on a fault) go into the trial's folder: a benchmark writes nowhere else,
    // and runs where HOME is unset (CI) still have a state folder. Set before the fork: the
    // child only calls what is safe between fork and exec.
    ::setenv("XDG_STATE_HOME", (dir + "/state").c_str(), 1);
    pid_ = ::fork();
    if (pid_ == 0) {
      // A session of its own with the slave as its controlling terminal, as a terminal
      // emulator starts a program.
      ::setsid();
      if (::chdir(dir.c_str()) != 0) ::_exit(125);
      const int fd = ::open(slave_path.c_str(), O_RDWR);
      if (fd < 0) ::_exit(126);
      ::ioctl(fd, TIOCSCTTY, 0);
      ::dup2(fd, STDIN_FILENO);
      ::dup2(fd, STDOUT_FILENO);
      const int err = ::open(stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (err >= 0) ::dup2(err, STDERR_FILENO);
      ::setenv("TERM", "xterm-256color", 1);
      ::unsetenv("NO_COLOR");
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    reader_ = std::thread([this] {
      std::array<char, 4096> buf{};
      while (!done_.load()) {
        const ssize_t n = ::read(master_, buf.data(), buf.size());
        if (n <= 0) {
          if (n < 0 && errno == EINTR) continue;
          break;  // EIO: the console closed its terminal
        }
      }
    });
  }
  ~ConsoleOnPty() {
    if (pid_ > 0) {
      ::kill(pid_, SIGTERM);
      ::waitpid(pid_, nullptr, 0);
    }
    done_ = true;
    if (master_ >= 0) ::close(master_);
    if (reader_.joinable()) reader_.join();
  }
  ConsoleOnPty(const ConsoleOnPty&) = delete;
  ConsoleOnPty& operator=(const ConsoleOnPty&) = delete;

  bool ok() const { return pid_ > 0; }
  /// Writes one key, as the terminal would on a key press.
  void key(char c) const { (void)!::write(master_, &c, 1); }
  bool running() const { return pid_ > 0 && ::waitpid(pid_, nullptr, WNOHANG) == 0; }
  /// Quits with q and waits up to 5 s; returns the exit status or -1.
  int quit() {
    // Quitting while armed asks for a second press within a second.
    key('q');
    std::this_thread::sleep_for(100ms);
    key('q');
    for (int i = 0; i < 500; ++i) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      }
      std::this_thread::sleep_for(10ms);
    }
    return -1;
  }

 private:
  int master_ = -1;
  pid_t pid_ = -1;
  std::atomic<bool> done_{false};
  std::thread reader_;
};

struct Result {
  int rate_hz = 0;
  int baud = 0;
  std::vector<double> latencies_ms;
  std::vector<int> moving_after_key;  ///< SYNC_WRITEs after the key that still moved
  int invalid = 0;                    ///< trials where the gait was not moving at the key
  int lost = 0;                       ///< trials without a frozen frame within the window
  double achieved_hz = 0.0;           ///< SYNC_WRITEs per second while running
  std::string error;
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
}

/// The goals changed over the last 20 ms: at 1000 Hz a joint moves less than a goal tick
/// between two frames now and then, so consecutive frames may repeat while the gait runs.
bool moving(const std::vector<Frame>& frames) {
  if (frames.size() < 2) return false;
  const Frame& last = frames.back();
  for (auto f = frames.rbegin() + 1; f != frames.rend(); ++f) {
    if (last.ns - f->ns >= 20'000'000) return f->goals != last.goals;
  }
  return false;
}

/// Polls the log until `pred` holds or `limit` passes.
template <class Pred>
bool wait_for(LogTail& log, Pred pred, std::chrono::milliseconds limit) {
  const auto give_up = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < give_up) {
    log.poll();
    if (pred()) return true;
    std::this_thread::sleep_for(2ms);
  }
  return false;
}

Result measure(int rate_hz, int baud, int trials, std::mt19937_64& rng) {
  Result r;
  r.rate_hz = rate_hz;
  r.baud = baud;
  std::string tmpl = (std::filesystem::temp_directory_path() / "snake-stop-XXXXXX").string();
  if (::mkdtemp(tmpl.data()) == nullptr) {
    r.error = "mkdtemp failed";
    return r;
  }
  const std::string dir = tmpl;
  const std::string log_path = dir + "/sync_writes.log";
  {
    snake::testing::EmulatorProcess sim(
        SNAKE_SERVO_SIM, {"--baud", std::to_string(baud), "--log-sync-writes", log_path});
    if (!sim.ok()) {
      r.error = sim.error();
      std::filesystem::remove_all(dir);
      return r;
    }
    ConsoleOnPty console({SNAKE_CONSOLE, "--port", sim.link(), "--baud", std::to_string(baud),
                          "--rate", std::to_string(rate_hz), "--gait", "sidewinding"},
                         dir);
    LogTail log(log_path);
    // Arm (again every half second until the console is up and writes goals).
    const bool armed = console.ok() && wait_for(
                                           log,
                                           [&] {
                                             if (!log.frames().empty()) return true;
                                             console.key('a');
                                             std::this_thread::sleep_for(500ms);
                                             return false;
                                           },
                                           20s);
    if (!armed) {
      r.error = console.running() ? "the console never armed or wrote no goals"
                                  : "the console exited at start";
      std::ifstream err(dir + "/console.stderr");
      std::string line;
      while (std::getline(err, line)) r.error += "\n    console: " + line;
    }
    std::uniform_real_distribution<double> delay_s(0.3, 0.8);
    std::int64_t running_ns = 0;
    std::size_t running_frames = 0;
    for (int trial = 0; armed && trial < trials && console.running(); ++trial) {
      console.key('s');
      if (!wait_for(
              log, [&] { return moving(log.frames()); }, 5s)) {
        r.error = "the gait did not start";
        break;
      }
      const std::size_t moving_from = log.frames().size();
      std::this_thread::sleep_for(std::chrono::duration<double>(delay_s(rng)));
      log.poll();
      const bool was_moving = moving(log.frames());
      const std::size_t before = log.frames().size();
      const std::int64_t key_ns = monotonic_ns();
      console.key(' ');
      std::this_thread::sleep_for(400ms);
      log.poll();
      const std::vector<Frame>& f = log.frames();
      if (before > moving_from + 1) {
        running_ns += f[before - 1].ns - f[moving_from].ns;
        running_frames += before - 1 - moving_from;
      }
      // Frames after the key (a frame logged just before the write cannot be its answer).
      std::size_t first = before;
      while (first < f.size() && f[first].ns < key_ns) ++first;
      if (!was_moving) {
        ++r.invalid;
      } else if (first == f.size()) {
        ++r.lost;
      } else {
        const std::vector<std::int32_t>& frozen = f.back().goals;
        std::size_t i = f.size() - 1;
        while (i > first && f[i - 1].goals == frozen) --i;
        r.latencies_ms.push_back(static_cast<double>(f[i].ns - key_ns) * 1e-6);
        r.moving_after_key.push_back(static_cast<int>(i - first));
      }
      console.key('c');  // clear the latch: armed, holding
      std::this_thread::sleep_for(200ms);
    }
    if (running_ns > 0) {
      r.achieved_hz =
          static_cast<double>(running_frames) / (static_cast<double>(running_ns) * 1e-9);
    }
    console.quit();
  }
  std::filesystem::remove_all(dir);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const int trials = argc > 1 ? std::atoi(argv[1]) : 30;
  std::vector<std::pair<int, int>> configs;
  for (int i = 2; i < argc; ++i) {
    int rate = 0;
    int baud = 0;
    if (std::sscanf(argv[i], "%d@%d", &rate, &baud) != 2) {
      std::fprintf(stderr, "usage: stop_latency_bench [TRIALS [RATE_HZ@BAUD...]]\n");
      return 2;
    }
    configs.emplace_back(rate, baud);
  }
  if (configs.empty()) configs.emplace_back(100, 1'000'000);

  std::mt19937_64 rng(std::random_device{}());
  std::printf("%8s %9s %7s %8s %8s %8s %8s %11s %9s\n", "rate", "baud", "trials", "p50 ms",
              "p90 ms", "max ms", "min ms", "moving max", "achieved");
  int status = 0;
  for (const auto& [rate, baud] : configs) {
    const Result r = measure(rate, baud, trials, rng);
    if (!r.error.empty()) {
      std::printf("%5d Hz %9d  n/a: %s\n", rate, baud, r.error.c_str());
      status = 1;
      continue;
    }
    const int moving_max =
        r.moving_after_key.empty()
            ? 0
            : *std::max_element(r.moving_after_key.begin(), r.moving_after_key.end());
    std::printf("%5d Hz %9d %7zu %8.2f %8.2f %8.2f %8.2f %11d %6.0f Hz", rate, baud,
                r.latencies_ms.size(), percentile(r.latencies_ms, 0.5),
                percentile(r.latencies_ms, 0.9), percentile(r.latencies_ms, 1.0),
                percentile(r.latencies_ms, 0.0), moving_max, r.achieved_hz);
    if (r.invalid > 0 || r.lost > 0) {
      std::printf("  (%d not moving at the key, %d without a frozen frame)", r.invalid, r.lost);
    }
    std::printf("\n");
    if (r.latencies_ms.empty()) status = 1;
  }
  std::printf(
      "  (latency: stop key written to the console's terminal -> first SYNC_WRITE with the frozen "
      "goals received by the emulator; moving max: most SYNC_WRITEs after the key that still "
      "moved; achieved: SYNC_WRITEs per second while running)\n");
  return status;
}

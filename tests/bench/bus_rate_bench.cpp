// The control rate held in real time, end to end: the real snake-console, headless, runs
// sidewinding for SECONDS at --rate RATE against snake-servo-sim at BAUD (16 servos of
// robots/snake16.toml unless told otherwise) and records every tick
// (--record into a temporary folder); the figures come from that recording:
//   ticks       ticks of the run proper (before the closing ramp to rest), against
//   expected    SECONDS x RATE (the loop skips a missed deadline rather than catching up);
//   overran     share of those ticks that started a whole period or more late (the overruns
//               column, a running count, stepping up);
//   late p99    99th percentile of how late a tick started after its deadline (late_ms);
//   achieved    ticks per second between the first and the last tick of the run;
//   fresh       share of ticks whose feedback was fresh for every servo (no stale_N set);
//   lost        ticks the console ran but could not record (its summary line), or "-".
//
// Usage: bus_rate_bench [--runs N] [SECONDS [RATE_HZ@BAUD[:ROBOT]...]]
//        (default: 5 s, 1000@4000000:snake16). ROBOT: robots/ROBOT.toml; a profile with several
//        [[bus]] (snake32) gets one snake-servo-sim --bus N per bus and one --port each.
// Wall-clock numbers: run on an otherwise idle machine. The emulator is a process of its own.

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../emulator/emulator_process.hpp"
#include "snake/config/robot_loader.hpp"

namespace {

using namespace std::chrono_literals;

struct Config {
  int rate_hz = 1000;
  int baud = 4000000;
  std::string robot = "snake16";  ///< robots/NAME.toml
};

struct Result {
  std::size_t ticks = 0;
  std::size_t expected = 0;
  std::size_t overran = 0;
  double late_p99_ms = 0.0;
  double late_max_ms = 0.0;
  double achieved_hz = 0.0;
  std::size_t fresh = 0;
  std::optional<unsigned long long> lost;
  std::string ended;  ///< the last state of the run proper
  std::string warning;
  std::string summary;  ///< the console's last line ("N ticks at R Hz on ...; ended ...")
  std::string latched;  ///< the summary of a run that ended latched, "" otherwise
  std::string error;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// One CSV line's fields (quoted fields unquoted; the events column is the only one quoted).
std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

/// Runs snake-console headless in `dir` and waits for it (killed after `limit_s`). Returns its
/// exit status, -1 when it did not end by itself.
int run_console(const std::vector<std::string>& args, const std::string& dir, double limit_s) {
  std::vector<std::string> words = args;
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  const std::string out = dir + "/console.stdout", err = dir + "/console.stderr";
  // Flight records (on a fault) go beside the recording, in the temporary folder; set before the
  // fork, as the child only calls what is safe between fork and exec.
  ::setenv("XDG_STATE_HOME", (dir + "/state").c_str(), 1);
  const pid_t pid = ::fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    if (::chdir(dir.c_str()) != 0) ::_exit(125);
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int in = ::open("/dev/null", O_RDONLY);
    if (o >= 0) ::dup2(o, STDOUT_FILENO);
    if (e >= 0) ::dup2(e, STDERR_FILENO);
    if (in >= 0) ::dup2(in, STDIN_FILENO);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(limit_s);
  int status = 0;
  while (::waitpid(pid, &status, WNOHANG) != pid) {
    if (std::chrono::steady_clock::now() > give_up) {
      ::kill(pid, SIGTERM);
      ::waitpid(pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(20ms);
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// The figures of a recording of `seconds` at `rate_hz`.
void analyse(const std::string& csv_path, double seconds, int rate_hz, Result& r) {
  std::ifstream in(csv_path);
  std::string line;
  if (!std::getline(in, line)) {
    r.error = "no recording at " + csv_path;
    return;
  }
  const std::vector<std::string> header = split_csv(line);
  auto column = [&](const std::string& name) -> std::optional<std::size_t> {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) return std::nullopt;
    return static_cast<std::size_t>(it - header.begin());
  };
  const auto t_col = column("t_s"), state_col = column("state"), late_col = column("late_ms"),
             overruns_col = column("overruns");
  std::vector<std::size_t> stale_cols;
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i].rfind("stale_", 0) == 0) stale_cols.push_back(i);
  }
  if (!t_col || !state_col || !late_col || !overruns_col || stale_cols.empty()) {
    r.error = "the recording lacks t_s, state, late_ms, overruns or stale_N";
    return;
  }
  std::vector<double> late_ms;
  double first_t = 0.0, last_t = 0.0;
  unsigned long long last_overruns = 0;
  bool ran = false;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = split_csv(line);
    if (f.size() < header.size() - 1) continue;  // a row cut short: not counted
    const std::string& state = f[*state_col];
    // The run proper ends where the closing ramp to rest begins (headless: motion.stop at the
    // end of --duration); a run that ended latched has no ramp.
    if (ran && state == "stopping") break;
    ran = ran || state == "running";
    const double t = std::atof(f[*t_col].c_str());
    const unsigned long long overruns = std::strtoull(f[*overruns_col].c_str(), nullptr, 10);
    if (r.ticks == 0) first_t = t;
    if (r.ticks > 0 && overruns > last_overruns) ++r.overran;
    last_overruns = overruns;
    last_t = t;
    late_ms.push_back(std::atof(f[*late_col].c_str()));
    bool fresh = true;
    for (std::size_t c : stale_cols) fresh = fresh && f[c] == "0";
    if (fresh) ++r.fresh;
    r.ended = state;
    ++r.ticks;
  }
  r.expected = static_cast<std::size_t>(std::lround(seconds * rate_hz));
  if (r.ticks > 1 && last_t > first_t) {
    r.achieved_hz = static_cast<double>(r.ticks - 1) / (last_t - first_t);
  }
  if (!late_ms.empty()) {
    std::sort(late_ms.begin(), late_ms.end());
    r.late_p99_ms =
        late_ms[static_cast<std::size_t>(0.99 * static_cast<double>(late_ms.size() - 1))];
    r.late_max_ms = late_ms.back();
  }
}

Result measure(const Config& c, double seconds) {
  Result r;
  std::string tmpl = (std::filesystem::temp_directory_path() / "snake-rate-XXXXXX").string();
  if (::mkdtemp(tmpl.data()) == nullptr) {
    r.error = "mkdtemp failed";
    return r;
  }
  const std::string dir = tmpl;
  const std::string robot = std::string(SNAKE_SOURCE_DIR) + "/robots/" + c.robot + ".toml";
  const snake::Loaded<snake::RobotModel> profile = snake::load_robot_file(robot);
  if (!profile.ok()) {
    r.error = "cannot load " + robot;
    std::filesystem::remove_all(dir);
    return r;
  }
  const std::size_t buses = profile.value->bus_layout().size();
  {
    // One emulator per bus of the profile (--bus N when it has several), one --port each.
    std::vector<std::unique_ptr<snake::testing::EmulatorProcess>> sims;
    const std::string csv = dir + "/run.csv";
    char duration[32];
    std::snprintf(duration, sizeof duration, "%g", seconds);
    std::vector<std::string> args = {SNAKE_CONSOLE,  "--headless",
                                     "--robot",      robot,
                                     "--gaits",      std::string(SNAKE_SOURCE_DIR) + "/gaits",
                                     "--gait",       "sidewinding",
                                     "--duration",   duration,
                                     "--rate",       std::to_string(c.rate_hz),
                                     "--baud",       std::to_string(c.baud),
                                     "--record",     csv,
                                     "--end",        "disarm",
                                     "--no-joystick"};
    for (std::size_t k = 0; k < buses; ++k) {
      std::vector<std::string> sim_args = {"--robot", robot, "--baud", std::to_string(c.baud)};
      if (buses > 1) sim_args.insert(sim_args.end(), {"--bus", std::to_string(k + 1)});
      sims.push_back(std::make_unique<snake::testing::EmulatorProcess>(SNAKE_SERVO_SIM, sim_args));
      if (!sims.back()->ok()) {
        r.error = sims.back()->error();
        sims.clear();
        std::filesystem::remove_all(dir);
        return r;
      }
      args.insert(args.end(), {"--port", sims.back()->link()});
    }
    const int status = run_console(args, dir, seconds + 60.0);
    const std::string errors = slurp(dir + "/console.stderr");
    std::istringstream lines(errors);
    for (std::string l; std::getline(lines, l);) {
      if (l.find("cannot hold") != std::string::npos) r.warning = l;
      const std::size_t lost = l.find(" TICKS LOST");
      if (l.find(" ticks at ") != std::string::npos) {
        r.summary = l;
        r.lost = 0;
        if (lost != std::string::npos) {
          const std::size_t from = l.rfind("; ", lost);
          r.lost =
              std::strtoull(l.c_str() + (from == std::string::npos ? 0 : from + 2), nullptr, 10);
        }
      }
    }
    // 3: the run ended latched in a fault or a stop (a stale servo at a rate the bus could not
    // carry): its recording still tells how far it got, and the row says how it ended.
    constexpr int kEndedInFault = 3;
    if (status != 0 && status != kEndedInFault) {
      r.error = "snake-console ended with status " + std::to_string(status) + ":\n" + errors;
    } else {
      analyse(csv, seconds, c.rate_hz, r);
      if (status == kEndedInFault) r.latched = r.summary.empty() ? "latched" : r.summary;
    }
  }
  std::filesystem::remove_all(dir);
  return r;
}

int usage() {
  std::fprintf(stderr, "usage: bus_rate_bench [--runs N] [SECONDS [RATE_HZ@BAUD[:ROBOT]...]]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 1;
  double seconds = 5.0;
  bool have_seconds = false;
  std::vector<Config> configs;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--runs" && i + 1 < argc) {
      runs = std::atoi(argv[++i]);
      if (runs < 1) return usage();
    } else if (!have_seconds) {
      seconds = std::atof(arg.c_str());
      have_seconds = true;
    } else {
      Config c;
      char robot[64] = "";
      const int n = std::sscanf(arg.c_str(), "%d@%d:%63s", &c.rate_hz, &c.baud, robot);
      if (n < 2) return usage();
      if (n == 3) c.robot = robot;
      configs.push_back(c);
    }
  }
  if (!(seconds > 0.0)) return usage();
  if (configs.empty()) configs.push_back({});

  std::printf("snake-console --headless, sidewinding, %g s\n", seconds);
  std::printf("%8s %9s %-8s %7s %8s %8s %9s %9s %10s %8s %6s\n", "rate", "baud", "robot", "ticks",
              "expected", "overran", "late p99", "late max", "achieved", "fresh", "lost");
  int status = 0;
  for (const Config& c : configs) {
    for (int run = 0; run < runs; ++run) {
      const Result r = measure(c, seconds);
      if (!r.error.empty()) {
        std::printf("%5d Hz %9d %-8s  n/a: %s\n", c.rate_hz, c.baud, c.robot.c_str(),
                    r.error.c_str());
        status = 1;
        continue;
      }
      const double ticks = static_cast<double>(std::max<std::size_t>(r.ticks, 1));
      const std::string lost = r.lost ? std::to_string(*r.lost) : std::string("-");
      std::printf("%5d Hz %9d %-8s %7zu %8zu %7.2f%% %6.3f ms %6.3f ms %7.1f Hz %7.2f%% %6s",
                  c.rate_hz, c.baud, c.robot.c_str(), r.ticks, r.expected,
                  100.0 * static_cast<double>(r.overran) / ticks, r.late_p99_ms, r.late_max_ms,
                  r.achieved_hz, 100.0 * static_cast<double>(r.fresh) / ticks, lost.c_str());
      if (r.ended != "running") std::printf("  (ended %s)", r.ended.c_str());
      std::printf("\n");
      if (!r.warning.empty()) std::printf("    console: %s\n", r.warning.c_str());
      if (!r.latched.empty()) {
        std::printf("    console: %s\n", r.latched.c_str());
        status = 1;
      }
      std::fflush(stdout);
    }
  }
  std::printf(
      "  (ticks: of the run proper, before the closing ramp; overran: ticks a period or more late, "
      "the deadlines between skipped; late: tick start after its deadline; achieved: ticks per "
      "second of the recording's clock; fresh: ticks with every servo's feedback fresh)\n");
  return status;
}

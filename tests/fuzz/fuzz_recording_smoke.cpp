// A deterministic stand-in for libFuzzer on the recording reader, built with any compiler: 5000
// inputs mutated (fixed seed) from a small recording of the current layout and one of the older
// layout. Given file names it replays them instead (a crash file from libFuzzer).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

const char* const kSeeds[] = {
    "t_s,tick,state,gait,source_kind,gait_time_s,phase_deg,speed,direction,on_side,late_ms,"
    "overruns,x_m,y_m,heading_deg,lateral.amplitude_deg,desired_deg_0,desired_deg_1,goal_deg_0,"
    "goal_deg_1,present_deg_0,present_deg_1,current_ma_0,current_ma_1,voltage_v_0,voltage_v_1,"
    "temperature_c_0,temperature_c_1,error_0,error_1,stale_0,stale_1,clamp_0,clamp_1,contact_0,"
    "contact_1,events\n"
    "0.000000,0,armed,sidewinding,gait,0.000000,0.0000,1.0000,1,0,0.120,0,0.0000,0.0000,0.00,30,"
    "1.5,-2.5,1.5,-2.5,1.4,-2.4,10.76,-5.38,12.1,12.1,30.0,31.0,0,0,0,0,0,0,1,0,\n"
    "0.010000,1,running,sidewinding,gait,0.010000,3.6000,1.0000,1,0,0.090,0,0.0010,,1.50,31,1.6,"
    "-2.6,1.6,-2.6,,-2.5,10.76,-5.38,12.1,12.1,30.0,31.0,0,4,1,0,1,0,1,1,\"mark: a, \"\"b\"\" | "
    "fault: module 1 hot\"\n",
    "t_s,tick,state,gait,gait_time_s,speed,direction,on_side,late_ms,overruns,extra_params,"
    "desired_deg_0,goal_deg_0,present_deg_0,current_ma_0,temperature_c_0,error_0,stale_0,clamp_0,"
    "events\n"
    "0.5,50,estop,crawl,0.5,1,1,0,0.1,0,\"a=1;b=2\",1,1,1,1,30,0,0,0,\n"
    "0.6,51,fault,crawl,0.6,1,-1,1,0.1,0,\"\",1,1,1,1,30,0,0,0,\"info: x\"\n",
};

struct Rng {
  std::uint64_t state;
  std::uint32_t next() {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<std::uint32_t>(state >> 33);
  }
  std::size_t below(std::size_t n) { return n == 0 ? 0 : next() % n; }
};

void run(const std::string& s) {
  LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1) {
    for (int i = 1; i < argc; ++i) {
      std::ifstream in(argv[i], std::ios::binary);
      run(std::string(std::istreambuf_iterator<char>(in), {}));
    }
    return 0;
  }
  // The characters a CSV's structure hangs on, and numbers at their edges.
  const char* const kPieces[] = {",",   "\"",         "\n",    "\r\n", "",    "nan",
                                 "inf", "-",          "1e309", "9999", "256", "0",
                                 "|",   " | fault: ", ";",     "=",    "\xff"};
  Rng rng{42};
  std::size_t inputs = 0;
  for (const char* seed : kSeeds) {
    const std::string base(seed);
    run(base);
    for (int i = 0; i < 2500; ++i, ++inputs) {
      std::string s = base;
      const std::size_t edits = 1 + rng.below(4);
      for (std::size_t e = 0; e < edits; ++e) {
        const std::size_t at = rng.below(s.size() + 1);
        switch (rng.below(4)) {
          case 0:
            s.insert(at, kPieces[rng.below(std::size(kPieces))]);
            break;
          case 1:
            if (at < s.size()) s.erase(at, 1 + rng.below(8));
            break;
          case 2:
            if (at < s.size()) s[at] = static_cast<char>(rng.next());
            break;
          default:
            s.resize(at);  // a file cut anywhere
            break;
        }
      }
      run(s);
    }
  }
  std::printf("%zu mutated recordings parsed\n", inputs);
  return 0;
}

// Whole sequence and gait files written from specs load back equal; an edited sequence keeps the
// operator's comments.

#include "snake/config/sequence_writer.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "diagnostic_text.hpp"
#include "sequence_text.hpp"
#include "snake/config/gait_loader.hpp"

using namespace snake;
using namespace snake::testing;

namespace {

void same_expressions(const std::vector<Expression>& a, const std::vector<Expression>& b,
                      std::span<const double> params) {
  REQUIRE(a.size() == b.size());
  for (std::size_t m = 0; m < a.size(); ++m) {
    INFO("module " << m);
    CHECK(a[m].text() == b[m].text());
    const double va = a[m].evaluate(params);
    const double vb = b[m].evaluate(params);
    CHECK((va == vb || (std::isnan(va) && std::isnan(vb))));
    CHECK(a[m].is_constant() == b[m].is_constant());
  }
}

/// Every field of two sequences (but where they were loaded from and written at).
void same_sequence(const SequenceSpec& a, const SequenceSpec& b) {
  CHECK(a.name == b.name);
  CHECK(a.description == b.description);
  CHECK(a.transition_s == b.transition_s);
  CHECK(a.loop == b.loop);
  CHECK(a.module_count == b.module_count);
  REQUIRE(a.params.size() == b.params.size());
  std::vector<double> values;
  for (std::size_t i = 0; i < a.params.size(); ++i) {
    CHECK(a.params[i].name == b.params[i].name);
    CHECK(a.params[i].value == b.params[i].value);
    CHECK(a.params[i].range.min == b.params[i].range.min);
    CHECK(a.params[i].range.max == b.params[i].range.max);
    CHECK(a.params[i].range.step == b.params[i].range.step);
    values.push_back(a.params[i].value);
  }
  REQUIRE(a.segments.size() == b.segments.size());
  for (std::size_t i = 0; i < a.segments.size(); ++i) {
    CHECK(a.segments[i].name == b.segments[i].name);
    CHECK(a.segments[i].first == b.segments[i].first);
    CHECK(a.segments[i].last == b.segments[i].last);
  }
  REQUIRE(a.phases.size() == b.phases.size());
  for (std::size_t p = 0; p < a.phases.size(); ++p) {
    INFO("phase " << p);
    const SequencePhase& x = a.phases[p];
    const SequencePhase& y = b.phases[p];
    CHECK(x.name == y.name);
    CHECK(x.interpolation == y.interpolation);
    CHECK(x.gait_name == y.gait_name);
    CHECK(x.end == y.end);
    CHECK(x.duration_s == y.duration_s);
    CHECK(x.cycles == y.cycles);
    CHECK(x.wait == y.wait);
    REQUIRE(x.keyframes.size() == y.keyframes.size());
    for (std::size_t k = 0; k < x.keyframes.size(); ++k) {
      INFO("keyframe " << k);
      CHECK(x.keyframes[k].name == y.keyframes[k].name);
      CHECK(x.keyframes[k].move_s == y.keyframes[k].move_s);
      CHECK(x.keyframes[k].hold_s == y.keyframes[k].hold_s);
      CHECK(x.keyframes[k].base_modules == y.keyframes[k].base_modules);
      same_expressions(x.keyframes[k].angles_deg, y.keyframes[k].angles_deg, values);
    }
  }
}

SequenceSpec loaded(const std::string& text, std::size_t modules = 6) {
  const Loaded<SequenceSpec> s = load_sequence_text(text, "w.toml", modules);
  for (const std::string& e : messages(s.diagnostics)) INFO(e);
  REQUIRE(s.ok());
  return *s.value;
}

/// A sequence using every field the format has.
const std::string kEverything = R"toml(kind = "sequence"
name = "everything"
description = "quotes \" and \\ and a tab\t, a degree sign °"
transition_s = 0.25
loop = true
interpolation = "linear"

[params.gap_in]
value = 8.0
min = 6.0
max = 13.0

[params.lift]
value = 0.1
min = -1.0
max = 1.0
step = 0.05

[segments]
tail = [4, 5]
front = [0, 2]

[[phase]]
name = "go"
gait = "wave"
duration_s = 4.5
wait = true

[[phase]]
name = "pose \"one\""
  [[phase.keyframe]]
  move_s = 0.1
  angles = [0, -0.0, 1e-7, 12.5, "gap_in * 2.54", "-asin(lift) + max(gap_in, 7)"]
  [[phase.keyframe]]
  name = "base by range"
  move_s = 2.0
  hold_s = 3.0
  base = [1, 3]
  [phase.keyframe.pose]
  front = "2 * 15"
  [[phase.keyframe]]
  name = "base by segment"
  move_s = 1.0
  base = "tail"

[[phase]]
name = "smooth one"
interpolation = "smooth"
  [[phase.keyframe]]
  move_s = 1.0
  [phase.keyframe.pose]
  m5 = "clamp(gap_in, 0, 10)"

[[phase]]
name = "until"
gait = "wave"
until = "operator"

[[phase]]
name = "cycles"
gait = "wave"
cycles = 0.5
)toml";

}  // namespace

TEST_CASE("A written sequence loads back equal, expressions as written", "[config][sequence]") {
  for (const std::string& text : {kSequence, kEverything}) {
    const SequenceSpec original = loaded(text);
    const std::string written = sequence_file_text(original);
    INFO(written);
    const SequenceSpec again = loaded(written);
    same_sequence(original, again);
    // Writing is a fixed point: what it writes it writes again.
    CHECK(sequence_file_text(again) == written);
  }
  const std::string written = sequence_file_text(loaded(kEverything));
  // Plain numbers stay numbers, expressions strings; constant expressions stay expressions.
  CHECK(written.find("angles = [0, -0.0, 1e-07, 12.5, \"gap_in * 2.54\"") != std::string::npos);
  CHECK(written.find("\"2 * 15\"") != std::string::npos);
  CHECK(written.find("base = \"tail\"") != std::string::npos);
  CHECK(written.find("base = [1, 3]") != std::string::npos);
}

TEST_CASE("An edited spec written and loaded again has the edits", "[config][sequence]") {
  SequenceSpec spec = loaded(kEverything);
  spec.loop = false;
  spec.transition_s = 2.0;
  spec.params[1].value = -0.5;
  SequencePhase& poses = spec.phases[1];
  std::swap(poses.keyframes[0], poses.keyframes[2]);
  poses.keyframes[0].angles_deg[3] = Expression::constant(-45.5);
  poses.keyframes[1].base_modules = {0, 1, 2};  // the segment 'front'
  poses.interpolation = Interpolation::Smooth;
  spec.phases.erase(spec.phases.begin() + 2);
  const std::string written = sequence_file_text(spec);
  INFO(written);
  same_sequence(spec, loaded(written));
  CHECK(written.find("base = \"front\"") != std::string::npos);
}

TEST_CASE("What the format cannot hold is refused, never written wrong", "[config][sequence]") {
  SequenceSpec spec = loaded(kSequence);
  SequenceSpec gap = spec;
  gap.phases[1].keyframes[1].base_modules = {1, 3};
  CHECK_THROWS_AS(sequence_file_text(gap), std::invalid_argument);
  SequenceSpec nan = spec;
  nan.phases[1].keyframes[0].move_s = std::nan("");
  CHECK_THROWS_AS(sequence_file_text(nan), std::invalid_argument);
  SequenceSpec short_pose = spec;
  short_pose.phases[1].keyframes[0].angles_deg.pop_back();
  CHECK_THROWS_AS(sequence_file_text(short_pose), std::invalid_argument);
  SequenceSpec empty = spec;
  empty.phases[1].keyframes.clear();
  CHECK_THROWS_AS(sequence_file_text(empty), std::invalid_argument);
}

namespace {

const std::string kCommented = R"(# Climb one step.
# Written by hand; teach-in keeps these lines.

kind = "sequence"
name = "steps"
description = "a test sequence"

# The step's height.
[params.height_mm]
value = 80.0
min = 40.0
max = 120.0

# Head and base.
[segments]
head = [0, 1]
base = [3, 5]

# Walk up to the step.
[[phase]]
name = "approach"
gait = "wave"
cycles = 2.0

# Not kept: a blank line separates it from the header.

[[phase]]
name = "lift head"
wait = true
  # Straight first.
  [[phase.keyframe]]
  name = "start"
  move_s = 1.0
  angles = [0, 0, 0, 0, 0, 0]
  # Up by a tenth of the step.
  # (two lines)
  [[phase.keyframe]]
  name = "raise"
  move_s = 1.5
  [phase.keyframe.pose]
  head = { vertical = "30 + height_mm / 10", lateral = 0 }

# This phase goes.
[[phase]]
name = "rest"
  [[phase.keyframe]]
  move_s = 1.0
)";

}  // namespace

TEST_CASE("A teach-in edit keeps the operator's comments and loads", "[config][sequence]") {
  SequenceSpec spec = loaded(kCommented);
  // The operator reorders the keyframes, adds one, deletes the last phase.
  SequencePhase& lift = spec.phases[1];
  std::swap(lift.keyframes[0], lift.keyframes[1]);
  Keyframe captured = lift.keyframes[1];
  captured.name = "captured";
  captured.angles_deg[2] = Expression::constant(12.0);
  lift.keyframes.push_back(captured);
  spec.phases.pop_back();

  const std::string written = sequence_file_text(spec, kCommented);
  INFO(written);
  same_sequence(spec, loaded(written));
  const auto at = [&](const std::string& s) { return written.find(s); };
  CHECK(
      written.starts_with("# Climb one step.\n# Written by hand; teach-in keeps these lines.\n\n"
                          "kind = \"sequence\"\n"));
  CHECK(at("# The step's height.\n[params.height_mm]\n") != std::string::npos);
  CHECK(at("# Head and base.\n[segments]\n") != std::string::npos);
  CHECK(at("# Walk up to the step.\n[[phase]]\nname = \"approach\"") != std::string::npos);
  CHECK(at("  # Up by a tenth of the step.\n  # (two lines)\n  [[phase.keyframe]]\n  name = "
           "\"raise\"") != std::string::npos);
  CHECK(at("  # Straight first.\n  [[phase.keyframe]]\n  name = \"start\"") != std::string::npos);
  // Each comment follows its keyframe: "raise" now comes first.
  CHECK(at("# Up by a tenth") < at("# Straight first."));
  CHECK(at("Not kept") == std::string::npos);
  CHECK(at("This phase goes") == std::string::npos);
  // Each comment once, the new keyframe without one.
  CHECK(std::count(written.begin(), written.end(), '#') == 8);
  CHECK(at("\n  [[phase.keyframe]]\n  name = \"captured\"") != std::string::npos);

  // An original that is not TOML gives its leading comment block only.
  const std::string broken = sequence_file_text(spec, "# just a note\n[[phase\n");
  CHECK(broken.starts_with("# just a note\n\nkind = \"sequence\"\n"));
  same_sequence(spec, loaded(broken));
}

namespace {

/// Every field of two gaits; tuning ranges compared as sets (the loader's order is its own).
void same_gait(const GaitSpec& a, const GaitSpec& b) {
  CHECK(a.name == b.name);
  CHECK(a.description == b.description);
  CHECK(a.transition_s == b.transition_s);
  for (Axis axis : {Axis::Vertical, Axis::Lateral}) {
    INFO(axis_name(axis));
    const AxisWave& x = a.axis(axis);
    const AxisWave& y = b.axis(axis);
    for (std::size_t k = 0; k < kWaveKeyCount; ++k) {
      CHECK(x.field(static_cast<WaveKey>(k)) == y.field(static_cast<WaveKey>(k)));
    }
    REQUIRE(x.extra.size() == y.extra.size());
    for (std::size_t i = 0; i < x.extra.size(); ++i) {
      CHECK(x.extra[i].amplitude_deg == y.extra[i].amplitude_deg);
      CHECK(x.extra[i].spatial_freq_deg == y.extra[i].spatial_freq_deg);
      CHECK(x.extra[i].temporal_freq_deg_s == y.extra[i].temporal_freq_deg_s);
      CHECK(x.extra[i].phase_deg == y.extra[i].phase_deg);
    }
  }
  REQUIRE(a.segments.size() == b.segments.size());
  for (std::size_t i = 0; i < a.segments.size(); ++i) {
    CHECK(a.segments[i].name == b.segments[i].name);
    CHECK(a.segments[i].from_fraction == b.segments[i].from_fraction);
    CHECK(a.segments[i].to_fraction == b.segments[i].to_fraction);
    for (std::size_t ax = 0; ax < 2; ++ax) {
      CHECK(a.segments[i].axes[ax].value == b.segments[i].axes[ax].value);
      CHECK(a.segments[i].axes[ax].negate == b.segments[i].axes[ax].negate);
    }
  }
  REQUIRE(a.corner_bend.has_value() == b.corner_bend.has_value());
  if (a.corner_bend) {
    CHECK(a.corner_bend->angle_deg == b.corner_bend->angle_deg);
    CHECK(a.corner_bend->start_module == b.corner_bend->start_module);
    CHECK(a.corner_bend->modules_per_cycle == b.corner_bend->modules_per_cycle);
    CHECK(a.corner_bend->repeat == b.corner_bend->repeat);
  }
  auto ranges = [](const GaitSpec& g) {
    std::vector<std::tuple<std::string, double, double, double>> out;
    for (const auto& [path, r] : g.tuning) out.emplace_back(path, r.min, r.max, r.step);
    std::sort(out.begin(), out.end());
    return out;
  };
  CHECK(ranges(a) == ranges(b));
}

GaitSpec gait_again(const GaitSpec& gait) {
  const std::string text = gait_file_text(gait);
  INFO(text);
  const Loaded<GaitSpec> again = load_gait_text(text, "fit.toml");
  for (const std::string& e : messages(again.diagnostics)) INFO(e);
  REQUIRE(again.ok());
  return *again.value;
}

}  // namespace

TEST_CASE("Every shipped gait written as a file loads back equal", "[config][sequence]") {
  const Loaded<GaitLibrary> lib = load_gait_dir(std::string(SNAKE_SOURCE_DIR) + "/gaits");
  REQUIRE(lib.ok());
  REQUIRE(lib.value->gaits.size() >= 11);
  bool segments = false, corner = false, tuning = false;
  for (const GaitSpec& g : lib.value->gaits) {
    INFO(g.name);
    same_gait(g, gait_again(g));
    segments = segments || !g.segments.empty();
    corner = corner || g.corner_bend.has_value();
    tuning = tuning || !g.tuning.empty();
  }
  CHECK((segments && corner && tuning));  // the shipped gaits use these
}

TEST_CASE("A fitted gait with every field written as a file loads back equal",
          "[config][sequence]") {
  const Loaded<GaitSpec> base = load_gait_text(kWaveGait, "wave.toml");
  REQUIRE(base.ok());
  GaitSpec g = *base.value;
  g.name = "fit_steps";
  g.description = "fitted to \"steps\": K = 3\nper axis";
  g.transition_s = 0.7;
  g.axis(Axis::Vertical).offset_deg = -3.25;
  g.axis(Axis::Vertical).amplitude_scale_head = 0.5;
  g.axis(Axis::Vertical).offset_scale_tail = 0.0;
  g.axis(Axis::Lateral).amplitude_scale_tail = 1.5;
  g.axis(Axis::Vertical).extra = {{5.5, 90.0, 360.0, 10.0}, {1.0 / 3.0, -45.0, 0.0, -90.0}};
  g.axis(Axis::Lateral).extra = {{2.0, 30.0, 180.0, 0.1}};
  Segment rear;
  rear.name = "rear";
  rear.from_fraction = 0.5;
  rear.to_fraction = 1.0;
  rear.axes[static_cast<std::size_t>(Axis::Lateral)]
      .value[static_cast<std::size_t>(WaveKey::Amplitude)] = 12.0;
  rear.axes[static_cast<std::size_t>(Axis::Lateral)]
      .negate[static_cast<std::size_t>(WaveKey::Phase)] = true;
  rear.axes[static_cast<std::size_t>(Axis::Vertical)]
      .negate[static_cast<std::size_t>(WaveKey::Offset)] = true;
  g.segments.push_back(rear);
  g.corner_bend = CornerBend{-30.0, 2.5, 0.75, true};
  g.tuning = {{"vertical.amplitude_deg", {0.0, 60.0, 0.5}},
              {"vertical.component2.phase_deg", {-180.0, 180.0, 1.0}},
              {"rear.lateral.amplitude_deg", {0.0, 40.0, 2.0}},
              {"corner_bend.angle_deg", {-90.0, 90.0, 5.0}}};
  same_gait(g, gait_again(g));
  // Defaults are not written: a scale of 1 stays implicit.
  CHECK(gait_file_text(g).find("amplitude_scale_tail = 1.0") == std::string::npos);
  g.transition_s = INFINITY;
  CHECK_THROWS_AS(gait_file_text(g), std::invalid_argument);
}

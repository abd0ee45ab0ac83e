// Sequence files load strictly: every way one can be wrong is its own diagnostic at line:column,
// an expression's at the character inside its string.

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "diagnostic_text.hpp"
#include "sequence_text.hpp"
#include "snake/config/gait_loader.hpp"

using namespace snake;
using namespace snake::testing;

namespace {

Errors sequence_errors(const std::string& text, std::size_t modules = 6) {
  return errors_of(load_sequence_text(text, "s.toml", modules));
}

/// The angles of a keyframe at the file's parameter values.
std::vector<double> angles_of(const SequenceSpec& spec, const Keyframe& k) {
  std::vector<double> values;
  for (const SequenceParam& p : spec.params) values.push_back(p.value);
  std::vector<double> out;
  for (const Expression& e : k.angles_deg) out.push_back(e.evaluate(values));
  return out;
}

}  // namespace

TEST_CASE("A sequence file loads into its spec", "[config][sequence]") {
  const Loaded<SequenceSpec> loaded = load_sequence_text(kSequence, "s.toml", 6);
  for (const std::string& e : messages(loaded.diagnostics)) INFO(e);
  REQUIRE(loaded.ok());
  const SequenceSpec& s = *loaded.value;
  CHECK(s.name == "steps");
  CHECK(s.description == "a test sequence");
  CHECK(s.source_path == "s.toml");
  CHECK(s.transition_s == 1.5);
  CHECK_FALSE(s.loop);
  CHECK(s.module_count == 6);
  REQUIRE(s.params.size() == 1);
  CHECK(s.params[0].name == "height_mm");
  CHECK(s.params[0].value == 80.0);
  CHECK(s.params[0].range.min == 40.0);
  CHECK(s.params[0].range.max == 120.0);
  CHECK(s.params[0].range.step == 5.0);
  REQUIRE(s.segments.size() == 2);
  CHECK(s.segments[0].name == "head");
  CHECK(s.segments[1].first == 3);
  CHECK(s.segments[1].last == 5);
  REQUIRE(s.phases.size() == 2);

  const SequencePhase& approach = s.phases[0];
  CHECK(approach.is_gait());
  CHECK(approach.gait_name == "wave");
  CHECK_FALSE(approach.gait.has_value());  // resolved when the folder loads
  CHECK(approach.end == GaitPhaseEnd::Cycles);
  CHECK(approach.cycles == 2.0);
  CHECK_FALSE(approach.wait);
  CHECK(approach.interpolation == Interpolation::Smooth);  // the file's default
  CHECK(approach.where.line == 18);                        // its gait's name
  CHECK(approach.where.column == 8);

  const SequencePhase& lift = s.phases[1];
  CHECK_FALSE(lift.is_gait());
  CHECK(lift.name == "lift head");
  CHECK(lift.interpolation == Interpolation::Linear);
  CHECK(lift.wait);
  CHECK(lift.where.line == 21);
  REQUIRE(lift.keyframes.size() == 2);
  CHECK(lift.keyframes[0].name == "start");
  CHECK(lift.keyframes[0].move_s == 1.0);
  CHECK(lift.keyframes[0].hold_s == 0.0);
  CHECK(lift.keyframes[0].base_modules.empty());
  CHECK(lift.keyframes[0].where.line == 25);
  const Keyframe& raise = lift.keyframes[1];
  CHECK(raise.name == "raise");
  CHECK(raise.move_s == 1.5);
  CHECK(raise.hold_s == 0.5);
  CHECK(raise.base_modules == std::vector<std::size_t>{3, 4, 5});
  // head's vertical module (0) gets the expression, its lateral one (1) 0, then m2 = -20.
  CHECK(angles_of(s, raise) == std::vector<double>{38.0, 0.0, -20.0, 0.0, 0.0, 0.0});
  CHECK(raise.angles_deg[0].text() == "30 + height_mm / 10");
  CHECK(s.param_names() == std::vector<std::string>{"height_mm"});
}

TEST_CASE("A pose's vertical and lateral follow the robot's even_module_axis",
          "[config][sequence]") {
  const Loaded<SequenceSpec> loaded = load_sequence_text(kSequence, "s.toml", 6, Axis::Lateral);
  REQUIRE(loaded.ok());
  const SequenceSpec& s = *loaded.value;
  // Even modules lateral: head's vertical module is module 1.
  CHECK(angles_of(s, s.phases[1].keyframes[1]) ==
        std::vector<double>{0.0, 38.0, -20.0, 0.0, 0.0, 0.0});
}

TEST_CASE("A pose is applied in file order and keeps what it does not give", "[config][sequence]") {
  // toml++ sorts keys by name ("base" before "m4"): the file wrote m4 first, so base wins.
  const std::string text = edit(kSequence, "  m2 = -20\n", "  m4 = 5\n  base = 10\n") +
                           "  [[phase.keyframe]]\n  move_s = 1.0\n  [phase.keyframe.pose]\n"
                           "  m0 = \"-height_mm / 4\"\n";
  const Loaded<SequenceSpec> loaded = load_sequence_text(text, "s.toml", 6);
  for (const std::string& e : messages(loaded.diagnostics)) INFO(e);
  REQUIRE(loaded.ok());
  const SequenceSpec& s = *loaded.value;
  CHECK(angles_of(s, s.phases[1].keyframes[1]) ==
        std::vector<double>{38.0, 0.0, 0.0, 10.0, 10.0, 10.0});
  // The next keyframe changes module 0 only.
  CHECK(angles_of(s, s.phases[1].keyframes[2]) ==
        std::vector<double>{-20.0, 0.0, 0.0, 10.0, 10.0, 10.0});
}

TEST_CASE("Sequence keys are strict: unknown with a suggestion, typed, required",
          "[config][sequence]") {
  std::string text = edit(kSequence, "transition_s = 1.5", "transiton_s = 1.5");
  text = edit(text, "wait = true", "wait = \"yes\"");
  text = edit(text, "description = \"a test sequence\"\n", "");
  text = edit(text, "  move_s = 1.5\n", "");
  CHECK(sequence_errors(text) ==
        Errors{"s.toml:1:1: error: missing key 'description' in the top level",
               "s.toml:3:1: error: unknown key 'transiton_s' in the top level (did you mean "
               "'transition_s'?)",
               "s.toml:23:8: error: 'wait' in [[phase]] #2 must be true or false, not a string",
               "s.toml:28:3: error: missing key 'move_s' in [[phase.keyframe]] #2 of [[phase]] "
               "#2"});
}

TEST_CASE("An unknown kind is the only error reported", "[config][sequence]") {
  CHECK(sequence_errors(edit(kSequence, "kind = \"sequence\"", "kind = \"sequense\"")) ==
        Errors{"s.toml:1:8: error: 'kind' is 'sequense'; the only kind is 'sequence' (a gait "
               "file has no 'kind', but [vertical] and [lateral] tables)"});
}

TEST_CASE("A keyframe needs an angle for every module", "[config][sequence]") {
  CHECK(sequence_errors(edit(kSequence, "[0, 0, 0, 0, 0, 0]", "[0, 0, 0, 0, 0]")) ==
        Errors{"s.toml:28:12: error: 'angles' in [[phase.keyframe]] #1 of [[phase]] #2 has 5 "
               "angles; the robot has 6 modules (one angle each, head first)"});
  CHECK(sequence_errors(edit(kSequence, "[0, 0, 0, 0, 0, 0]", "[0, 0, true, 0, 0, 0]")) ==
        Errors{"s.toml:28:19: error: angle 2 of 'angles' must be a number or an expression "
               "string, not a boolean"});
}

TEST_CASE("A pose names segments and modules of the robot", "[config][sequence]") {
  std::string text = edit(kSequence, "  head = {", "  hed = {");
  text = edit(text, "  m2 = -20", "  m6 = -20");
  CHECK(sequence_errors(text) ==
        Errors{"s.toml:35:3: error: unknown segment or module 'hed' in the pose (the robot's "
               "modules are m0 to m5) (did you mean 'head'?)",
               "s.toml:36:3: error: unknown segment or module 'm6' in the pose (the robot's "
               "modules are m0 to m5) (did you mean 'm0'?)"});
  CHECK(sequence_errors(edit(kSequence, "lateral = 0 }", "lateral = 0, roll = 0 }")) ==
        Errors{"s.toml:35:59: error: unknown key 'roll' in 'head' in the pose"});
  CHECK(sequence_errors(edit(kSequence, "head = [0, 1]", "head = [0, 0]")) ==
        Errors{"s.toml:35:56: error: segment 'head' has no lateral module"});
}

TEST_CASE("Segments lie within the robot and do not overlap", "[config][sequence]") {
  std::string text = edit(kSequence, "base = [3, 5]", "base = [1, 5]\ntail = [5, 6]\nm1 = [2, 2]");
  CHECK(sequence_errors(text) ==
        Errors{"s.toml:14:8: error: segment 'base' [1, 5] overlaps segment 'head' [0, 1]",
               "s.toml:15:8: error: segment 'tail' in [segments] is [5, 6]; it must have first "
               "<= last within the robot's modules 0 to 5",
               "s.toml:16:1: error: segment name 'm1' must be lower case letters, digits and "
               "'_', starting with a letter, and not 'vertical', 'lateral' or a module (m0, "
               "m1...)"});
  CHECK(sequence_errors(edit(kSequence, "head = [0, 1]", "head = [1, 0]")) ==
        Errors{"s.toml:13:8: error: segment 'head' in [segments] is [1, 0]; it must have first "
               "<= last within the robot's modules 0 to 5"});
  CHECK(sequence_errors(edit(kSequence, "head = [0, 1]", "head = \"0..1\"")) ==
        Errors{"s.toml:13:8: error: segment 'head' in [segments] must be [first, last], two "
               "module indices (0 = head)"});
}

TEST_CASE("A keyframe's base names a segment or a range of modules", "[config][sequence]") {
  CHECK(sequence_errors(edit(kSequence, "base = \"base\"", "base = \"bsae\"")) ==
        Errors{"s.toml:33:10: error: 'base' names no segment: 'bsae' (did you mean 'base'?)"});
  CHECK(sequence_errors(edit(kSequence, "base = \"base\"", "base = [4, 9]")) ==
        Errors{"s.toml:33:10: error: 'base' is [4, 9]; it must have first <= last within the "
               "robot's modules 0 to 5"});
  const Loaded<SequenceSpec> range =
      load_sequence_text(edit(kSequence, "base = \"base\"", "base = [2, 3]"), "s.toml", 6);
  REQUIRE(range.ok());
  CHECK(range.value->phases[1].keyframes[1].base_modules == std::vector<std::size_t>{2, 3});
}

TEST_CASE("Parameter ranges are min < max with the value within", "[config][sequence]") {
  CHECK(sequence_errors(edit(kSequence, "value = 80.0", "value = 130.0")) ==
        Errors{"s.toml:7:9: error: 'value' in [params.height_mm] is 130, outside its range "
               "[40, 120]"});
  // The expression using the broken parameter is not reported as well.
  CHECK(sequence_errors(edit(kSequence, "min = 40.0", "min = 140.0")) ==
        Errors{"s.toml:8:7: error: 'min' in [params.height_mm] must be below 'max'"});
  CHECK(sequence_errors(edit(kSequence, "step = 5.0", "step = 0.0")) ==
        Errors{"s.toml:10:8: error: 'step' in [params.height_mm] must be above 0 and at most "
               "max - min"});
  CHECK(sequence_errors(edit(kSequence, "max = 120.0\n", "")) ==
        Errors{"s.toml:6:1: error: missing key 'max' in [params.height_mm]"});
  CHECK(sequence_errors(edit(kSequence, "[params.height_mm]", "[params.pi]")) ==
        Errors{"s.toml:6:9: error: parameter name 'pi' must be lower case letters, digits and "
               "'_', starting with a letter, and not a word of expressions (pi, sin...)",
               // The expression names a parameter the file no longer has.
               "s.toml:35:29: error: 'vertical' of 'head': unknown parameter 'height_mm'"});
  const Loaded<SequenceSpec> no_step =
      load_sequence_text(edit(kSequence, "step = 5.0\n", ""), "s.toml", 6);
  REQUIRE(no_step.ok());
  CHECK(no_step.value->params[0].range.step == 4.0);  // (120 - 40) / 20
}

TEST_CASE("Keyframe times are finite, moves above 0 and holds not below", "[config][sequence]") {
  std::string text = edit(kSequence, "move_s = 1.0", "move_s = 0.0");
  text = edit(text, "hold_s = 0.5", "hold_s = -1.0");
  text = edit(text, "move_s = 1.5", "move_s = inf");
  CHECK(sequence_errors(text) ==
        Errors{"s.toml:27:12: error: 'move_s' in [[phase.keyframe]] #1 of [[phase]] #2 must be "
               "above 0 (seconds from the pose before)",
               "s.toml:31:12: error: 'move_s' in [[phase.keyframe]] #2 of [[phase]] #2 is inf, "
               "outside [-1000000, 1000000]",
               "s.toml:32:12: error: 'hold_s' in [[phase.keyframe]] #2 of [[phase]] #2 is -1, "
               "outside [0, 1000000]"});
}

TEST_CASE("A gait phase ends one way exactly", "[config][sequence]") {
  CHECK(sequence_errors(edit(kSequence, "cycles = 2.0", "cycles = 2.0\nduration_s = 4.0")) ==
        Errors{"s.toml:20:1: error: gait phase 'approach' gives both 'cycles' and 'duration_s'; "
               "give exactly one of 'cycles', 'duration_s' and 'until'"});
  CHECK(sequence_errors(edit(kSequence, "cycles = 2.0\n", "")) ==
        Errors{"s.toml:16:1: error: gait phase 'approach' must say when it ends: give 'cycles', "
               "'duration_s' or 'until = \"operator\"'"});
  CHECK(sequence_errors(edit(kSequence, "cycles = 2.0", "cycles = -1.0")) ==
        Errors{"s.toml:19:10: error: 'cycles' in gait phase 'approach' must be above 0"});
  CHECK(sequence_errors(edit(kSequence, "cycles = 2.0", "until = \"done\"")) ==
        Errors{"s.toml:19:9: error: 'until' in [[phase]] #1 is 'done'; expected one of "
               "'operator'"});
  CHECK(sequence_errors(edit(kSequence, "cycles = 2.0", "until = \"operator\"\nwait = false")) ==
        Errors{"s.toml:20:8: error: gait phase 'approach' ends when the operator says so, so it "
               "always waits: 'wait = false' cannot hold"});
  const Loaded<SequenceSpec> gate =
      load_sequence_text(edit(kSequence, "cycles = 2.0", "until = \"operator\""), "s.toml", 6);
  REQUIRE(gate.ok());
  CHECK(gate.value->phases[0].end == GaitPhaseEnd::Operator);
  CHECK(gate.value->phases[0].wait);
  const Loaded<SequenceSpec> timed =
      load_sequence_text(edit(kSequence, "cycles = 2.0", "duration_s = 4.0"), "s.toml", 6);
  REQUIRE(timed.ok());
  CHECK(timed.value->phases[0].end == GaitPhaseEnd::Time);
  CHECK(timed.value->phases[0].duration_s == 4.0);
}

TEST_CASE("A phase is a gait phase or a keyframe phase, never both or neither",
          "[config][sequence]") {
  CHECK(sequence_errors(edit(kSequence, "cycles = 2.0\n",
                             "cycles = 2.0\n  [[phase.keyframe]]\n  move_s = 1.0\n")) ==
        Errors{"s.toml:20:3: error: gait phase 'approach' also has keyframes; a phase either "
               "runs a gait or moves through keyframes"});
  const std::string no_keyframe = kSequence.substr(0, kSequence.find("  [[phase.keyframe]]"));
  CHECK(sequence_errors(no_keyframe) ==
        Errors{"s.toml:21:1: error: phase 'lift head' has no keyframe: give one or more "
               "[[phase.keyframe]] tables, or 'gait' for a gait phase"});
  CHECK(sequence_errors(edit(kSequence, "wait = true", "wait = true\ncycles = 3.0")) ==
        Errors{"s.toml:25:10: error: 'cycles' in [[phase]] #2 is for a gait phase, and phase "
               "'lift head' names no 'gait'"});
}

TEST_CASE("An expression error points at its character in the string", "[config][sequence]") {
  CHECK(sequence_errors(edit(kSequence, "30 + height_mm", "30 + heigth_mm")) ==
        Errors{"s.toml:35:29: error: 'vertical' of 'head': unknown parameter 'heigth_mm' (did "
               "you mean 'height_mm'?)"});
  CHECK(sequence_errors(edit(kSequence, "30 + height_mm / 10", "30 + (height_mm / 10")) ==
        Errors{"s.toml:35:44: error: 'vertical' of 'head': expected ')'"});
  // Escapes take more characters in the file than bytes in the value.
  CHECK(sequence_errors(edit(kSequence, "\"30 + height_mm / 10\"", "\"\\u0033\\u0030 + foo\"")) ==
        Errors{"s.toml:35:39: error: 'vertical' of 'head': unknown parameter 'foo'"});
  // A literal string has none; a multi-line one spans lines.
  CHECK(sequence_errors(edit(kSequence, "  m2 = -20", "  m2 = '''\n  1 + bad'''")) ==
        Errors{"s.toml:37:7: error: 'm2' in the pose: unknown parameter 'bad'"});
  CHECK(sequence_errors(edit(kSequence, "  m2 = -20", "  m2 = \"sin(30\"")) ==
        Errors{"s.toml:36:15: error: 'm2' in the pose: expected ')'"});
}

TEST_CASE("An expression must be finite at the file's parameter values", "[config][sequence]") {
  CHECK(sequence_errors(edit(kSequence, "\"30 + height_mm / 10\"", "\"asin(height_mm / 10)\"")) ==
        Errors{"s.toml:35:23: error: 'vertical' of 'head' 'asin(height_mm / 10)' is not a "
               "finite number at the file's parameter values (height_mm = 80)"});
  CHECK(sequence_errors(edit(kSequence, "[0, 0, 0, 0, 0, 0]", "[0, 0, \"1 / 0\", 0, 0, 0]")) ==
        Errors{"s.toml:28:19: error: angle 2 of 'angles' '1 / 0' is not a finite number at the "
               "file's parameter values"});
  CHECK(sequence_errors(edit(kSequence, "[0, 0, 0, 0, 0, 0]", "[0, 0, nan, 0, 0, 0]")) ==
        Errors{"s.toml:28:19: error: angle 2 of 'angles' is nan, not a finite number"});
}

TEST_CASE("Independent problems of one file are all reported, in file order",
          "[config][sequence]") {
  std::string text = edit(kSequence, "name = \"steps\"", "name = \"Steps\"");
  text = edit(text, "interpolation = \"linear\"", "interpolation = \"cubic\"");
  text = edit(text, "base = \"base\"", "base = \"bsae\"");
  text = edit(text, "30 + height_mm", "30 + heigth_mm");
  CHECK(sequence_errors(text) ==
        Errors{"s.toml:2:8: error: 'name' must be lower case letters, digits and '_', starting "
               "with a letter (it is used by --gait)",
               "s.toml:23:17: error: 'interpolation' in [[phase]] #2 is 'cubic'; expected one of "
               "'smooth', 'linear'",
               "s.toml:33:10: error: 'base' names no segment: 'bsae' (did you mean 'base'?)",
               "s.toml:35:29: error: 'vertical' of 'head': unknown parameter 'heigth_mm' (did "
               "you mean 'height_mm'?)"});
}

TEST_CASE("A sequence without phases or with a non-table phase is an error", "[config][sequence]") {
  const std::string head = kSequence.substr(0, kSequence.find("[[phase]]"));
  CHECK(sequence_errors(head) == Errors{"s.toml:1:1: error: missing key 'phase' in the top level"});
  CHECK(sequence_errors("phase = 3\n" + head) ==
        Errors{"s.toml:1:9: error: 'phase' in the top level must be an array of tables "
               "([[phase]]), not an integer"});
}

TEST_CASE("No sequence number is NaN, infinite or out of range", "[config][sequence]") {
  // Each place once per hostile value; the one diagnostic points at the value.
  struct Place {
    std::string from;
    std::string to;  // with V for the value
    int line;
    int column;
  };
  const std::vector<Place> places = {
      {"transition_s = 1.5", "transition_s = V", 4, 16},
      {"value = 80.0", "value = V", 7, 9},
      {"step = 5.0", "step = V", 10, 8},
      {"cycles = 2.0", "cycles = V", 19, 10},
      {"move_s = 1.5", "move_s = V", 31, 12},
      {"hold_s = 0.5", "hold_s = V", 32, 12},
      {"[0, 0, 0, 0, 0, 0]", "[0, V, 0, 0, 0, 0]", 28, 16},
      {"m2 = -20", "m2 = V", 36, 8},
      {"lateral = 0 }", "lateral = V }", 35, 56},
  };
  for (const Place& p : places) {
    for (const std::string v : {"nan", "+nan", "-nan", "inf", "+inf", "-inf", "1e308", "-1e308"}) {
      const std::string text = edit(kSequence, p.from, edit(p.to, "V", v));
      INFO(text);
      const Errors errors = sequence_errors(text);
      REQUIRE(errors.size() == 1);
      CHECK(errors[0].starts_with("s.toml:" + std::to_string(p.line) + ":" +
                                  std::to_string(p.column) + ": error: "));
    }
  }
  // An angle beyond a turn, written or computed.
  CHECK(sequence_errors(edit(kSequence, "m2 = -20", "m2 = 400")) ==
        Errors{"s.toml:36:8: error: 'm2' in the pose is 400 degrees, outside [-360, 360]"});
  CHECK(sequence_errors(edit(kSequence, "m2 = -20", "m2 = \"height_mm * 5\"")) ==
        Errors{"s.toml:36:8: error: 'm2' in the pose 'height_mm * 5' is 400 degrees, outside "
               "[-360, 360]"});
}

TEST_CASE("A file with CRLF line ends is located the same", "[config][sequence]") {
  std::string crlf;
  for (char c : edit(kSequence, "30 + height_mm", "30 + heigth_mm")) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  CHECK(sequence_errors(crlf) ==
        Errors{"s.toml:35:29: error: 'vertical' of 'head': unknown parameter 'heigth_mm' (did "
               "you mean 'height_mm'?)"});
}

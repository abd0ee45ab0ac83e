// Keyframe angles of a sequence file: numbers or expressions of its parameters, checked.
#pragma once

// Private to the config module (sequence_loader.cpp reads files with it).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "snake/core/diagnostic.hpp"
#include "snake/gait/expression.hpp"
#include "toml_reader.hpp"

namespace snake::config {

/// The largest joint angle a keyframe may give, either way: anything beyond is no pose, only a
/// risk of overflowing the interpolation.
inline constexpr double kMaxAngleDeg = 360.0;

/// Reads the angles of one sequence file: a number, or an expression string of the file's
/// parameters that parses (an error located at its character in `source`, the file's text) and
/// is finite and within kMaxAngleDeg at the parameters' file values.
class AngleReader {
 public:
  AngleReader(std::string_view source, const std::string& path, Diagnostics& diags)
      : source_(source), path_(path), diags_(diags) {}

  /// Declares the file's next parameter. A broken one (`ok` false, already reported) keeps its
  /// name, so that an expression using it is not reported again, nor evaluated.
  void add_param(const std::string& name, double value, bool ok);
  const std::vector<std::string>& param_names() const { return names_; }

  /// The angle at `node`; `what` names it in messages ("'head' in the pose").
  std::optional<Expression> read(const toml::node& node, const std::string& what);

 private:
  bool within_a_turn(const toml::node& node, const std::string& what, double deg);
  void error_at(Position p, std::string message);

  std::string_view source_;
  const std::string& path_;
  Diagnostics& diags_;
  std::vector<std::string> names_;
  std::vector<double> values_;
  std::vector<std::size_t> broken_;
};

}  // namespace snake::config

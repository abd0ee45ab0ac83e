// Reads a sequence file's keyframe angles: numbers, or expressions located and checked finite.
#include "angle_reader.hpp"

#include <cmath>

#include "snake/core/did_you_mean.hpp"

namespace snake::config {
namespace {

std::string quoted(std::string_view s) {
  std::string out(1, '\'');
  out.append(s).append(1, '\'');
  return out;
}

}  // namespace

void AngleReader::add_param(const std::string& name, double value, bool ok) {
  if (!ok) broken_.push_back(names_.size());
  names_.push_back(name);
  values_.push_back(value);
}

void AngleReader::error_at(Position p, std::string message) {
  diags_.push_back({path_, p.line, p.column, std::move(message)});
}

bool AngleReader::within_a_turn(const toml::node& node, const std::string& what, double deg) {
  if (std::fabs(deg) <= kMaxAngleDeg) return true;
  error_at(position_of(node), what + " is " + format_number(deg) + " degrees, outside [-" +
                                  format_number(kMaxAngleDeg) + ", " + format_number(kMaxAngleDeg) +
                                  "]");
  return false;
}

std::optional<Expression> AngleReader::read(const toml::node& node, const std::string& what) {
  if (auto i = node.value_exact<std::int64_t>()) {
    const auto deg = static_cast<double>(*i);
    if (!within_a_turn(node, what, deg)) return std::nullopt;
    return Expression::constant(deg);
  }
  if (auto f = node.value_exact<double>()) {
    if (!std::isfinite(*f)) {
      error_at(position_of(node), what + " is " + format_number(*f) + ", not a finite number");
      return std::nullopt;
    }
    if (!within_a_turn(node, what, *f)) return std::nullopt;
    return Expression::constant(*f);
  }
  auto text = node.value_exact<std::string>();
  if (!text) {
    error_at(position_of(node),
             what + " must be a number or an expression string, not " + type_name(node));
    return std::nullopt;
  }
  std::string error;
  std::size_t offset = 0;
  auto e = Expression::parse(*text, names_, error, offset);
  if (!e) {
    constexpr std::string_view kUnknown = "unknown parameter '";
    if (error.starts_with(kUnknown)) {
      const std::string word = error.substr(kUnknown.size(), error.size() - kUnknown.size() - 1);
      if (auto s = did_you_mean(word, names_)) error += " (did you mean '" + *s + "'?)";
    }
    error_at(string_char_position(source_, node, offset), what + ": " + error);
    return std::nullopt;
  }
  for (std::size_t p : broken_) {
    if (e->uses(p)) return e;  // its parameter is reported; its value means nothing yet
  }
  const double value = e->evaluate(values_);
  if (!std::isfinite(value)) {
    std::string at_values;
    for (std::size_t p = 0; p < names_.size(); ++p) {
      if (!e->uses(p)) continue;
      at_values +=
          (at_values.empty() ? " (" : ", ") + names_[p] + " = " + format_number(values_[p]);
    }
    if (!at_values.empty()) at_values += ")";
    error_at(position_of(node), what + " " + quoted(*text) +
                                    " is not a finite number at the file's parameter values" +
                                    at_values);
    return std::nullopt;
  }
  if (!within_a_turn(node, what + " " + quoted(*text), value)) return std::nullopt;
  return e;
}

}  // namespace snake::config

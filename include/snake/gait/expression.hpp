#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace snake {

/// An arithmetic expression of a sequence file's named parameters ("-asin(stair_height_mm / 114)"),
/// for re-targeting: one keyframe file serves several step sizes. Compiled once at load into a
/// small stack program; evaluated allocation-free, so a re-plan between phases may run in the tick.
///
/// Grammar: numbers, parameter names, + - * / ^ (power, right-associative), unary minus,
/// parentheses, the constant `pi`, and the functions sin cos tan (of degrees), asin acos atan
/// (to degrees), atan2(y, x) (degrees), sqrt, abs, min(a, b), max(a, b), clamp(x, lo, hi).
/// Angles are degrees throughout, the unit of every angle in the files.
class Expression {
 public:
  /// The deepest evaluation stack an expression may need; deeper ones are refused at parse.
  static constexpr std::size_t kMaxStack = 32;

  Expression() = default;  ///< the constant 0
  static Expression constant(double value);

  /// Parses `text`; parameter names are looked up in `param_names` (an index into the values
  /// evaluate() is given). On failure: nothing, `error` says what is wrong and `error_offset` is
  /// the 0-based byte offset in `text` where it was found.
  static std::optional<Expression> parse(std::string_view text,
                                         std::span<const std::string> param_names,
                                         std::string& error, std::size_t& error_offset);

  /// The value for the given parameter values (indexed as the names at parse). NaN when the
  /// result is not finite (division by zero, asin of 2, a NaN parameter): callers check.
  /// Allocation-free.
  double evaluate(std::span<const double> params) const;

  bool is_constant() const;
  /// Whether the value depends on parameter `index`.
  bool uses(std::size_t index) const;
  /// As written in the file; for a constant, its shortest round-trip decimal form.
  const std::string& text() const { return text_; }

  enum class Op : std::uint8_t {
    Number,
    Param,
    Add,
    Sub,
    Mul,
    Div,
    Pow,
    Neg,
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Atan2,
    Sqrt,
    Abs,
    Min,
    Max,
    Clamp,
  };
  struct Instruction {
    Op op = Op::Number;
    double number = 0.0;    ///< Number
    std::size_t param = 0;  ///< Param
  };

 private:
  std::vector<Instruction> program_{{Op::Number, 0.0, 0}};
  std::string text_ = "0";
};

}  // namespace snake

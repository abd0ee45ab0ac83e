#include "snake/gait/expression.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <numbers>

namespace snake {
namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

struct Function {
  std::string_view name;
  Expression::Op op;
  int arity;
};
constexpr std::array kFunctions{
    Function{"sin", Expression::Op::Sin, 1},     Function{"cos", Expression::Op::Cos, 1},
    Function{"tan", Expression::Op::Tan, 1},     Function{"asin", Expression::Op::Asin, 1},
    Function{"acos", Expression::Op::Acos, 1},   Function{"atan", Expression::Op::Atan, 1},
    Function{"atan2", Expression::Op::Atan2, 2}, Function{"sqrt", Expression::Op::Sqrt, 1},
    Function{"abs", Expression::Op::Abs, 1},     Function{"min", Expression::Op::Min, 2},
    Function{"max", Expression::Op::Max, 2},     Function{"clamp", Expression::Op::Clamp, 3},
};

bool name_start(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
}
bool name_char(char c) {
  return name_start(c) || (c >= '0' && c <= '9');
}

/// Recursive descent straight into the stack program (postfix order).
class Parser {
 public:
  Parser(std::string_view text, std::span<const std::string> names) : text_(text), names_(names) {}

  bool parse(std::vector<Expression::Instruction>& out) {
    out_ = &out;
    if (!expression()) return false;
    skip_space();
    if (pos_ != text_.size()) return fail("unexpected '" + std::string(1, text_[pos_]) + "'");
    return true;
  }
  const std::string& error() const { return error_; }
  std::size_t error_offset() const { return error_at_; }

 private:
  bool fail(std::string message) {
    if (error_.empty()) {
      error_ = std::move(message);
      error_at_ = pos_;
    }
    return false;
  }
  void skip_space() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t')) ++pos_;
  }
  bool take(char c) {
    skip_space();
    if (pos_ < text_.size() && text_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  void emit(Expression::Op op, double number = 0.0, std::size_t param = 0) {
    out_->push_back({op, number, param});
  }

  bool expression() {
    if (!term()) return false;
    for (;;) {
      if (take('+')) {
        if (!term()) return false;
        emit(Expression::Op::Add);
      } else if (take('-')) {
        if (!term()) return false;
        emit(Expression::Op::Sub);
      } else {
        return true;
      }
    }
  }
  bool term() {
    if (!unary()) return false;
    for (;;) {
      if (take('*')) {
        if (!unary()) return false;
        emit(Expression::Op::Mul);
      } else if (take('/')) {
        if (!unary()) return false;
        emit(Expression::Op::Div);
      } else {
        return true;
      }
    }
  }
  bool unary() {
    if (++depth_ > 64) return fail("expression nested too deeply");
    bool ok = false;
    if (take('-')) {
      ok = unary();
      if (ok) emit(Expression::Op::Neg);
    } else if (take('+')) {
      ok = unary();
    } else {
      ok = power();
    }
    --depth_;
    return ok;
  }
  bool power() {
    if (!primary()) return false;
    if (take('^')) {
      if (!unary()) return false;  // right-associative: 2^3^2 = 2^(3^2); 2^-1 allowed
      emit(Expression::Op::Pow);
    }
    return true;
  }
  bool primary() {
    skip_space();
    if (pos_ >= text_.size()) return fail("expected a number, a parameter or '('");
    const char c = text_[pos_];
    if (c == '(') {
      ++pos_;
      if (!expression()) return false;
      if (!take(')')) return fail("expected ')'");
      return true;
    }
    if ((c >= '0' && c <= '9') || c == '.') return number();
    if (name_start(c)) return name();
    return fail("unexpected '" + std::string(1, c) + "'");
  }
  bool number() {
    double value = 0.0;
    const char* first = text_.data() + pos_;
    const auto [end, ec] = std::from_chars(first, text_.data() + text_.size(), value);
    if (ec != std::errc() || !std::isfinite(value)) return fail("not a number");
    pos_ += static_cast<std::size_t>(end - first);
    emit(Expression::Op::Number, value);
    return true;
  }
  bool name() {
    const std::size_t start = pos_;
    while (pos_ < text_.size() && name_char(text_[pos_])) ++pos_;
    const std::string_view word = text_.substr(start, pos_ - start);
    skip_space();
    if (pos_ < text_.size() && text_[pos_] == '(') {
      for (const Function& f : kFunctions) {
        if (f.name != word) continue;
        ++pos_;
        for (int a = 0; a < f.arity; ++a) {
          if (a > 0 && !take(','))
            return fail(std::string(word) + "() takes " + std::to_string(f.arity) + " arguments");
          if (!expression()) return false;
        }
        if (!take(')')) {
          return fail(take(',') ? std::string(word) + "() takes " + std::to_string(f.arity) +
                                      (f.arity == 1 ? " argument" : " arguments")
                                : std::string("expected ')'"));
        }
        emit(f.op);
        return true;
      }
      pos_ = start;
      return fail("unknown function '" + std::string(word) + "'");
    }
    if (word == "pi") {
      emit(Expression::Op::Number, std::numbers::pi);
      return true;
    }
    for (std::size_t i = 0; i < names_.size(); ++i) {
      if (names_[i] == word) {
        emit(Expression::Op::Param, 0.0, i);
        return true;
      }
    }
    pos_ = start;
    return fail("unknown parameter '" + std::string(word) + "'");
  }

  std::string_view text_;
  std::span<const std::string> names_;
  std::vector<Expression::Instruction>* out_ = nullptr;
  std::size_t pos_ = 0;
  int depth_ = 0;
  std::string error_;
  std::size_t error_at_ = 0;
};

/// How many values `op` takes off the stack (it always pushes one).
int arity(Expression::Op op) {
  using Op = Expression::Op;
  switch (op) {
    case Op::Number:
    case Op::Param:
      return 0;
    case Op::Neg:
    case Op::Sin:
    case Op::Cos:
    case Op::Tan:
    case Op::Asin:
    case Op::Acos:
    case Op::Atan:
    case Op::Sqrt:
    case Op::Abs:
      return 1;
    case Op::Clamp:
      return 3;
    default:
      return 2;
  }
}

std::string shortest(double value) {
  std::array<char, 32> buf{};
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), value);
  return ec == std::errc() ? std::string(buf.data(), end) : std::string("0");
}

}  // namespace

Expression Expression::constant(double value) {
  Expression e;
  e.program_ = {{Op::Number, value, 0}};
  e.text_ = shortest(value);
  return e;
}

std::optional<Expression> Expression::parse(std::string_view text,
                                            std::span<const std::string> param_names,
                                            std::string& error, std::size_t& error_offset) {
  std::vector<Instruction> program;
  Parser parser(text, param_names);
  if (!parser.parse(program)) {
    error = parser.error();
    error_offset = parser.error_offset();
    return std::nullopt;
  }
  std::size_t depth = 0;
  for (const Instruction& i : program) {
    depth = depth - static_cast<std::size_t>(arity(i.op)) + 1;
    if (depth > kMaxStack) {
      error = "expression nested too deeply";
      error_offset = 0;
      return std::nullopt;
    }
  }
  Expression e;
  e.program_ = std::move(program);
  e.text_ = std::string(text);
  return e;
}

double Expression::evaluate(std::span<const double> params) const {
  std::array<double, kMaxStack> stack{};
  std::size_t top = 0;  // values on the stack
  for (const Instruction& i : program_) {
    double r = 0.0;
    const int n = arity(i.op);
    const double a = n >= 1 ? stack[top - static_cast<std::size_t>(n)] : 0.0;
    const double b = n >= 2 ? stack[top - static_cast<std::size_t>(n) + 1] : 0.0;
    const double c = n >= 3 ? stack[top - 1] : 0.0;
    switch (i.op) {
      case Op::Number:
        r = i.number;
        break;
      case Op::Param:
        r = i.param < params.size() ? params[i.param] : NAN;
        break;
      case Op::Add:
        r = a + b;
        break;
      case Op::Sub:
        r = a - b;
        break;
      case Op::Mul:
        r = a * b;
        break;
      case Op::Div:
        r = a / b;
        break;
      case Op::Pow:
        r = std::pow(a, b);
        break;
      case Op::Neg:
        r = -a;
        break;
      case Op::Sin:
        r = std::sin(a / kDegPerRad);
        break;
      case Op::Cos:
        r = std::cos(a / kDegPerRad);
        break;
      case Op::Tan:
        r = std::tan(a / kDegPerRad);
        break;
      case Op::Asin:
        r = std::asin(a) * kDegPerRad;
        break;
      case Op::Acos:
        r = std::acos(a) * kDegPerRad;
        break;
      case Op::Atan:
        r = std::atan(a) * kDegPerRad;
        break;
      case Op::Atan2:
        r = std::atan2(a, b) * kDegPerRad;
        break;
      case Op::Sqrt:
        r = std::sqrt(a);
        break;
      case Op::Abs:
        r = std::fabs(a);
        break;
      // NaN in, NaN out (std::fmin would drop it and hide a bad parameter).
      case Op::Min:
        r = std::isnan(a) || std::isnan(b) ? NAN : std::min(a, b);
        break;
      case Op::Max:
        r = std::isnan(a) || std::isnan(b) ? NAN : std::max(a, b);
        break;
      case Op::Clamp:
        r = std::isnan(a) || !(b <= c) ? NAN : std::clamp(a, b, c);
        break;
    }
    top -= static_cast<std::size_t>(n);
    stack[top++] = r;
  }
  const double value = top == 1 ? stack[0] : NAN;
  return std::isfinite(value) ? value : NAN;
}

bool Expression::is_constant() const {
  for (const Instruction& i : program_) {
    if (i.op == Op::Param) return false;
  }
  return true;
}

bool Expression::uses(std::size_t index) const {
  for (const Instruction& i : program_) {
    if (i.op == Op::Param && i.param == index) return true;
  }
  return false;
}

}  // namespace snake

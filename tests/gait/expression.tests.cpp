#include "snake/gait/expression.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

using namespace snake;
using Catch::Matchers::WithinAbs;

namespace {

const std::vector<std::string> kNames{"stair_height_mm", "gap_in", "k"};

double eval(const std::string& text, std::vector<double> values = {80.0, 9.0, 2.0}) {
  std::string error;
  std::size_t at = 0;
  const std::optional<Expression> e = Expression::parse(text, kNames, error, at);
  INFO(text << ": " << error);
  REQUIRE(e);
  return e->evaluate(values);
}

/// The error and its offset for a text that must not parse.
std::pair<std::string, std::size_t> refused(const std::string& text) {
  std::string error;
  std::size_t at = 0;
  const std::optional<Expression> e = Expression::parse(text, kNames, error, at);
  INFO(text);
  REQUIRE_FALSE(e);
  return {error, at};
}

}  // namespace

TEST_CASE("Expressions: arithmetic with the usual precedence", "[gait][expression]") {
  CHECK(eval("1 + 2 * 3") == 7.0);
  CHECK(eval("(1 + 2) * 3") == 9.0);
  CHECK(eval("10 - 4 - 3") == 3.0);  // left-associative
  CHECK(eval("12 / 3 / 2") == 2.0);
  CHECK(eval("2 ^ 3 ^ 2") == 512.0);  // right-associative
  CHECK(eval("-2 ^ 2") == -4.0);      // unary minus binds looser than ^, as in maths
  CHECK(eval("2 ^ -1") == 0.5);
  CHECK(eval("--3") == 3.0);
  CHECK(eval(" 1.5e1 ") == 15.0);
}

TEST_CASE("Expressions: parameters and degree-based functions", "[gait][expression]") {
  CHECK(eval("stair_height_mm / 2") == 40.0);
  CHECK(eval("gap_in * 25.4") == Approx(228.6));
  CHECK_THAT(eval("sin(30)"), WithinAbs(0.5, 1e-12));
  CHECK_THAT(eval("cos(60)"), WithinAbs(0.5, 1e-12));
  CHECK_THAT(eval("asin(0.5)"), WithinAbs(30.0, 1e-12));
  CHECK_THAT(eval("atan2(1, 1)"), WithinAbs(45.0, 1e-12));
  CHECK_THAT(eval("pi"), WithinAbs(M_PI, 1e-15));
  CHECK(eval("min(k, 5) + max(k, 5)") == 7.0);
  CHECK(eval("clamp(stair_height_mm, 10, 50)") == 50.0);
  CHECK(eval("abs(-k) + sqrt(16)") == 6.0);
  CHECK_THAT(eval("-asin(stair_height_mm / 114)", {57.0, 0, 0}), WithinAbs(-30.0, 1e-9));
}

TEST_CASE("Expressions: a result that is not finite is NaN, never a number", "[gait][expression]") {
  CHECK(std::isnan(eval("1 / 0")));
  CHECK(std::isnan(eval("asin(2)")));
  CHECK(std::isnan(eval("sqrt(-1)")));
  CHECK(std::isnan(eval("k", {0, 0, NAN})));
  CHECK(std::isnan(eval("min(k, 3)", {0, 0, NAN})));  // min must not drop a NaN
  CHECK(std::isnan(eval("clamp(1, 5, 2)")));          // an empty range
  CHECK(std::isnan(eval("10 ^ 400")));
}

TEST_CASE("Expressions: what they use", "[gait][expression]") {
  std::string error;
  std::size_t at = 0;
  const auto e = Expression::parse("gap_in * 2", kNames, error, at);
  REQUIRE(e);
  CHECK(e->uses(1));
  CHECK_FALSE(e->uses(0));
  CHECK_FALSE(e->is_constant());
  CHECK(e->text() == "gap_in * 2");
  const Expression c = Expression::constant(12.5);
  CHECK(c.is_constant());
  CHECK(c.text() == "12.5");
  CHECK(c.evaluate({}) == 12.5);
  CHECK(Expression().evaluate({}) == 0.0);
}

TEST_CASE("Expressions: errors say what and where", "[gait][expression]") {
  CHECK(refused("stair_height / 2") ==
        std::pair<std::string, std::size_t>("unknown parameter 'stair_height'", 0));
  CHECK(refused("1 + foo(2)") == std::pair<std::string, std::size_t>("unknown function 'foo'", 4));
  CHECK(refused("(1 + 2") == std::pair<std::string, std::size_t>("expected ')'", 6));
  CHECK(refused("1 +") ==
        std::pair<std::string, std::size_t>("expected a number, a parameter or '('", 3));
  CHECK(refused("2 3").first == "unexpected '3'");
  CHECK(refused("2 3").second == 2);
  CHECK(refused("min(1)").first == "min() takes 2 arguments");
  CHECK(refused("sin(1, 2)").first == "sin() takes 1 argument");
  CHECK(refused("").first == "expected a number, a parameter or '('");
  CHECK(refused("1 $ 2").first == "unexpected '$'");
  CHECK(refused(std::string(200, '(') + "1" + std::string(200, ')')).first ==
        "expression nested too deeply");
}

// The off-screen canvas every view draws into: UTF-8 in, cells out, nothing outside the grid.

#include "snake/view/text_canvas.hpp"

#include <catch2/catch.hpp>

#include <string>

using namespace snake;

namespace {

std::u32string row_cells(const TextCanvas& c, int y) {
  std::u32string out;
  for (int x = 0; x < c.width(); ++x) out += c.at(x, y).ch;
  return out;
}

}  // namespace

TEST_CASE("put decodes UTF-8 into one cell per code point", "[view]") {
  TextCanvas c(12, 1);
  CHECK(c.put(0, 0, "a°→●█b") == 6);
  CHECK(row_cells(c, 0) == U"a°→●█b      ");
  CHECK(c.row_text(0) == "a°→●█b      ");
}

TEST_CASE("put turns each invalid byte sequence into one replacement character", "[view]") {
  TextCanvas c(10, 1);
  // A stray continuation byte, an overlong '/', a surrogate, and a sequence cut short by 'x'.
  c.put(0, 0,
        "a\x80"
        "b\xC0\xAF"
        "c\xED\xA0\x80"
        "\xE2\x82x");
  CHECK(row_cells(c, 0) == U"a\uFFFDb\uFFFD\uFFFDc\uFFFD\uFFFD\uFFFD\uFFFD");
  TextCanvas d(4, 1);
  d.put(0, 0, "\xE2\x82x");  // the 'x' after a cut-short sequence survives
  CHECK(row_cells(d, 0) == U"\uFFFDx  ");
  CHECK(text_width("\xE2\x82x") == 2);
}

TEST_CASE("put never lets a control character into a cell", "[view]") {
  TextCanvas c(6, 1);
  c.put(0, 0, "a\tb\x1b[c");
  CHECK(row_cells(c, 0) == U"a b\uFFFD[c");
}

TEST_CASE("put clips to the canvas and to its maximum width", "[view]") {
  TextCanvas c(5, 2);
  CHECK(c.put(3, 0, "abcdef") == 2);
  CHECK(c.row_text(0) == "   ab");
  CHECK(c.put(-2, 1, "xyzuvw") == 4);
  CHECK(c.row_text(1) == "zuvw ");
  CHECK(c.put(0, 5, "nothing") == 0);
  TextCanvas d(8, 1);
  CHECK(d.put(1, 0, "abcdef", Role::Warn, 3) == 3);
  CHECK(d.row_text(0) == " abc    ");
  CHECK(d.at(1, 0).role == Role::Warn);
  CHECK(d.at(4, 0).role == Role::Normal);
}

TEST_CASE("box draws its border and its title in Unicode or ASCII", "[view]") {
  TextCanvas c(12, 3);
  c.box(0, 0, 12, 3, "gait");
  CHECK(c.to_text() == "┌ gait ────┐\n│          │\n└──────────┘");
  CHECK(c.at(2, 0).role == Role::Title);
  CHECK(c.at(0, 0).role == Role::Dim);
  TextCanvas a(12, 3);
  a.box(0, 0, 12, 3, "a title too long", Role::Dim, true);
  CHECK(a.to_text() == "+ a titl~ -+\n|          |\n+----------+");
}

TEST_CASE("to_text drops trailing spaces and joins rows with newlines", "[view]") {
  TextCanvas c(6, 3);
  c.put(1, 0, "ab");
  c.put(0, 2, "c");
  CHECK(c.to_text() == " ab\n\nc");
  c.fill(0, 0, 6, 3, U'#');
  CHECK(c.to_text() == "######\n######\n######");
}

TEST_CASE("a canvas of no size draws nothing and does not crash", "[view]") {
  TextCanvas c(0, 0);
  CHECK(c.put(0, 0, "x") == 0);
  c.box(0, 0, 5, 5, "t");
  c.fill(0, 0, 3, 3);
  CHECK(c.to_text().empty());
  TextCanvas n(-3, 2);
  CHECK(n.width() == 0);
}

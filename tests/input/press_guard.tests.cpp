// The two-press question: time is passed in, so no test waits.

#include "snake/input/press_guard.hpp"

#include <catch2/catch.hpp>

using namespace snake;

TEST_CASE("a second press of the same key within the window confirms", "[input]") {
  PressGuard guard;
  constexpr int kDisarm = 1;
  CHECK_FALSE(guard.press(kDisarm, 10.0));
  CHECK(guard.asking(10.0));
  CHECK(guard.asking(kDisarm, 10.5));
  CHECK(guard.press(kDisarm, 10.6));
  // Confirmed: the question is closed, and the next press asks again.
  CHECK_FALSE(guard.asking(10.6));
  CHECK_FALSE(guard.press(kDisarm, 10.7));
  CHECK(guard.press(kDisarm, 11.7));  // exactly at the window's end still counts
}

TEST_CASE("a press after the window asks again instead of confirming", "[input]") {
  PressGuard guard(1.0);
  CHECK_FALSE(guard.press(7, 0.0));
  CHECK_FALSE(guard.asking(1.5));
  CHECK_FALSE(guard.press(7, 1.5));  // too late: a new question
  CHECK(guard.asking(7, 2.0));
  CHECK(guard.press(7, 2.4));
}

TEST_CASE("another key's press does not confirm, and replaces the question", "[input]") {
  PressGuard guard;
  CHECK_FALSE(guard.press(1, 0.0));
  CHECK_FALSE(guard.press(2, 0.2));
  CHECK_FALSE(guard.asking(1, 0.3));
  CHECK_FALSE(guard.press(1, 0.4));
  CHECK(guard.press(1, 0.5));
  // cancel() forgets the question.
  CHECK_FALSE(guard.press(3, 1.0));
  guard.cancel();
  CHECK_FALSE(guard.asking(1.1));
  CHECK_FALSE(guard.press(3, 1.2));
}

TEST_CASE("ask() opens a question without a counted press", "[input]") {
  PressGuard guard;
  guard.ask(9, 5.0);
  CHECK(guard.asking(9, 5.9));
  CHECK(guard.press(9, 5.9));
  // A clock that goes backwards confirms nothing.
  guard.ask(9, 5.0);
  CHECK_FALSE(guard.press(9, 4.0));
}

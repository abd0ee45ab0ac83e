// What the key-handler tests share: bindings built as a keymap file would make them.
#pragma once

#include <catch2/catch.hpp>

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "snake/control/actions.hpp"
#include "snake/input/keymap.hpp"

namespace snake {

inline Binding bind(std::string chord, std::string_view action,
                    BindingMode mode = BindingMode::Toggle, std::vector<std::string> args = {}) {
  std::string error;
  const std::optional<Command> c = make_command(action, args, error);
  INFO(error);
  REQUIRE(c.has_value());
  Binding b;
  b.chord = std::move(chord);
  b.command = *c;
  b.command.held = mode == BindingMode::Hold;
  b.mode = mode;
  b.action_text = std::string(action);
  return b;
}

}  // namespace snake

// The two-press confirmation for keys that act on the robot in a way a slip must not cause.
#include "snake/input/press_guard.hpp"

namespace snake {

bool PressGuard::press(int key, double now_s) {
  if (asking(key, now_s)) {
    open_ = false;
    return true;
  }
  ask(key, now_s);
  return false;
}

void PressGuard::ask(int key, double now_s) {
  open_ = true;
  key_ = key;
  asked_at_s_ = now_s;
}

bool PressGuard::asking(double now_s) const {
  // A clock that went backwards (it should not) counts as outside the window: ask again.
  return open_ && now_s >= asked_at_s_ && now_s - asked_at_s_ <= window_s_;
}

}  // namespace snake

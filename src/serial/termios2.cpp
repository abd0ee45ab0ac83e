// Arbitrary baud rates through Linux termios2 (not in the glibc headers).
#include "termios2.hpp"

#include <cerrno>
#include <cstdlib>

// Deliberately not <termios.h>: its struct termios clashes with the kernel's.
#include <asm/termbits.h>
#include <sys/ioctl.h>

namespace snake::serial_detail {

namespace {

int get(int fd, termios2& tio) {
  return ioctl(fd, TCGETS2, &tio) == 0 ? 0 : errno;
}

void set_speed_fields(termios2& tio, int baud) {
  tio.c_cflag &= ~static_cast<tcflag_t>(CBAUD | (CBAUD << IBSHIFT));
  tio.c_cflag |= BOTHER | (BOTHER << IBSHIFT);
  tio.c_ispeed = static_cast<speed_t>(baud);
  tio.c_ospeed = static_cast<speed_t>(baud);
}

int apply(int fd, const termios2& tio, int baud) {
  if (ioctl(fd, TCSETS2, &tio) != 0) return errno;
  return check_baud(fd, baud);
}

}  // namespace

int configure_raw_8n1(int fd, int baud) {
  termios2 tio{};
  if (const int err = get(fd, tio); err != 0) return err;
  // What cfmakeraw(3) does: no input or output processing, no echo, no signals, 8 bits.
  tio.c_iflag &= ~static_cast<tcflag_t>(IGNBRK | BRKINT | PARMRK | ISTRIP | INLCR | IGNCR | ICRNL |
                                        IXON | IXOFF | IXANY | INPCK);
  tio.c_oflag &= ~static_cast<tcflag_t>(OPOST);
  tio.c_lflag &= ~static_cast<tcflag_t>(ECHO | ECHONL | ICANON | ISIG | IEXTEN);
  tio.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | CSTOPB | CRTSCTS);
  tio.c_cflag |= CS8 | CREAD | CLOCAL;
  // VMIN = VTIME = 0: read() returns what is there at once; the waiting happens in ppoll, where
  // the timeout has microsecond resolution instead of VTIME's tenths of a second.
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  set_speed_fields(tio, baud);
  return apply(fd, tio, baud);
}

int set_baud(int fd, int baud) {
  termios2 tio{};
  if (const int err = get(fd, tio); err != 0) return err;
  set_speed_fields(tio, baud);
  return apply(fd, tio, baud);
}

int check_baud(int fd, int baud) {
  // A driver that cannot make the rate falls back to another one (8250 and ftdi_sio pick 9600)
  // and says so only in the kernel log; the read-back shows it. Servos at the wrong rate are just
  // silent, which is far harder to diagnose than a refusal here. A 0 read-back means the driver
  // does not report speeds at all.
  termios2 back{};
  if (const int err = get(fd, back); err != 0) return err;
  const long got = static_cast<long>(back.c_ospeed);
  if (got != 0 && std::labs(got - baud) * 100 > static_cast<long>(baud) * 3) return EINVAL;
  return 0;
}

int flush_input(int fd) {
  return ioctl(fd, TCFLSH, TCIFLUSH) == 0 ? 0 : errno;
}

}  // namespace snake::serial_detail

// Arbitrary baud rates through Linux termios2 (not in the glibc headers).
#pragma once

// Private to src/serial. The kernel's struct termios2 (asm/termbits.h) cannot share a translation
// unit with glibc's <termios.h>, so every use of it lives in termios2.cpp behind these functions.

namespace snake::serial_detail {

/// Raw 8N1 (the flags cfmakeraw clears), receiver on, modem lines ignored, no hardware or
/// software flow control, VMIN = VTIME = 0, and `baud` set exactly through BOTHER so that
/// 1, 2, 3, 4 and 4.5 Mbps work. Returns 0 or an errno value (ENOTTY: not a terminal).
int configure_raw_8n1(int fd, int baud);

/// Only the line rate, through BOTHER. Returns 0 or an errno value.
int set_baud(int fd, int baud);

/// 0 when the line rate the driver reports is within 3 % of `baud` (or it reports none), EINVAL
/// when the driver made another rate of it, another errno value when it cannot be read.
int check_baud(int fd, int baud);

/// tcflush(TCIFLUSH). Returns 0 or an errno value.
int flush_input(int fd);

}  // namespace snake::serial_detail

// Names of transport and bus results, for messages.
#include "snake/bus/transport.hpp"

#include "snake/bus/servo_bus.hpp"

namespace snake {

const char* transport_status_name(TransportStatus status) {
  switch (status) {
    case TransportStatus::Ok:
      return "ok";
    case TransportStatus::Timeout:
      return "timeout";
    case TransportStatus::Disconnected:
      return "disconnected";
    case TransportStatus::Error:
      return "error";
  }
  return "unknown";
}

const char* bus_status_name(BusStatus status) {
  switch (status) {
    case BusStatus::Ok:
      return "ok";
    case BusStatus::Partial:
      return "partial";
    case BusStatus::Fault:
      return "fault";
  }
  return "unknown";
}

}  // namespace snake

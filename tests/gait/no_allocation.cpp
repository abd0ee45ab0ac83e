// Sampling, advancing the phase and the edit-rate bounds allocate nothing: counted by a
// replacement of every form of the global operator new, in an executable of its own.

#include <catch2/catch.hpp>

#include <atomic>
#include <cstdlib>
#include <new>
#include <string>
#include <vector>

#include "snake/gait/edit_rate.hpp"
#include "snake/gait/gait_params.hpp"
#include "snake/gait/gait_sampler.hpp"
#include "test_robot.hpp"

namespace {

std::atomic<long> g_allocations{0};

void* counted(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(size == 0 ? 1 : size);
}

void* counted_aligned(std::size_t size, std::align_val_t align) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  const std::size_t a = std::max(static_cast<std::size_t>(align), sizeof(void*));
  void* p = nullptr;
  return posix_memalign(&p, a, size == 0 ? a : size) == 0 ? p : nullptr;
}

void* or_throw(void* p) {
  if (p == nullptr) throw std::bad_alloc();
  return p;
}

}  // namespace

// Every form, so that nothing (the nothrow and aligned ones included) reaches another allocator
// whose memory this free() would then release.
void* operator new(std::size_t size) {
  return or_throw(counted(size));
}
void* operator new[](std::size_t size) {
  return or_throw(counted(size));
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  return counted(size);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  return counted(size);
}
void* operator new(std::size_t size, std::align_val_t a) {
  return or_throw(counted_aligned(size, a));
}
void* operator new[](std::size_t size, std::align_val_t a) {
  return or_throw(counted_aligned(size, a));
}
void* operator new(std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
  return counted_aligned(size, a);
}
void* operator new[](std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
  return counted_aligned(size, a);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  std::free(p);
}

using namespace snake;

namespace {

/// Everything the engine offers: two components, two segments (one with its own frequency), a bend.
GaitSpec everything() {
  GaitSpec g = testing::two_axis_gait({29, 45, 180, 0}, {29, 45, 180, 45});
  g.axis(Axis::Lateral).amplitude_scale_head = 0.4;
  g.axis(Axis::Vertical).extra.push_back({5, 135, 540, 0});
  Segment front;
  front.name = "front";
  front.to_fraction = 0.3;
  front.axes[1].value[static_cast<std::size_t>(WaveKey::Offset)] = 10.0;
  front.axes[0].value[static_cast<std::size_t>(WaveKey::TemporalFreq)] = 90.0;
  Segment rear;
  rear.name = "rear";
  rear.from_fraction = 0.5;
  rear.axes[1].negate[static_cast<std::size_t>(WaveKey::Phase)] = true;
  g.segments = {front, rear};
  g.corner_bend = CornerBend{60.0, 1.0, 1.25, true};
  return g;
}

}  // namespace

TEST_CASE("The allocation counter counts", "[gait][alloc]") {
  // Without this the other test could pass with a counter that never moves.
  const long before = g_allocations.load();
  auto* v = new std::vector<double>(100);
  auto* nothrow = new (std::nothrow) double[4];
  const long after = g_allocations.load();
  delete[] nothrow;
  delete v;
  CHECK(after - before == 3);  // the vector object, its buffer, the array
}

TEST_CASE("Sampling and advancing the phase allocate nothing", "[gait][alloc]") {
  const RobotModel robot = testing::test_robot(64);
  GaitSpec gait = everything();
  const GaitSampler sampler(robot);
  GaitFrame frame(64);
  WavePhase phase;
  phase.reset(gait, 12.5);  // sizing allocates: outside the counted stretch
  std::vector<std::string> paths;
  for (const ParamRef& p : gait_params(gait)) paths.push_back(p.path);
  double checksum = 0.0;

  const long before = g_allocations.load();
  for (int tick = 0; tick < 1000; ++tick) {
    gait.axis(Axis::Lateral).base.temporal_freq_deg_s = 180.0 + 0.02 * tick;  // a live edit
    phase.advance(gait, tick < 500 ? 0.01 : -0.01);
    sampler.sample(gait, phase, tick % 2 ? Orientation::OnSide : Orientation::Upright, frame, 0.9);
    checksum += frame.desired_deg[63] + sampler.raw_angle(gait, 5, phase, Orientation::Upright);
    for (const std::string& p : paths) checksum += max_edit_rate(gait, p, robot, 240.0);
    checksum += peak_joint_speed_deg_s(gait, robot) + phase.head_phase_deg();
    checksum += clamp_to_range(checksum, ParamRange{-1e9, 1e9, 1.0});
  }
  phase.reset(gait, 3.0);  // a reset for a gait of the same shape reuses the storage
  const long allocations = g_allocations.load() - before;

  CHECK(std::isfinite(checksum));
  CHECK(allocations == 0);
}

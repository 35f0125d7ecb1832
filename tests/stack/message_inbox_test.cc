// The inbox hands messages to the stack in one order, whatever the interleaving of streams.
#include "thicket/stack/message_inbox.h"

#include <gtest/gtest.h>

#include <random>

#include "stack_setup.h"
#include "thicket/core/timestamp.h"

namespace thicket::stack {
namespace {

using test::down_camera;
using test::library;
using test::points_options;

// One step's messages of a synthetic flight at 50 Hz: a goal, a reset, poses moving forward,
// IMU samples at 200 Hz, ranges, and points of a wall ahead at 5 Hz.
std::vector<StackMessage> step_messages(long k) {
  const double dt = 0.02, t = k * dt;
  std::vector<StackMessage> m;
  m.reserve(16);  // no moves of the variants (GCC 12 warns, wrongly, on them)
  if (k == 0) {
    GoalMessage goal;
    goal.goal = {core::Vec3(0, 0, 1.5), core::Vec3::UnitX()};
    m.emplace_back(goal);
    ResetMessage reset;
    reset.T_world_body = core::pose_from_xyz_ypr({0, 0, 1.5}, 0, 0, 0);
    m.emplace_back(reset);
  }
  for (int i = 3; i >= 0; --i) {
    core::ImuSample s;
    s.t_s = t - i * dt / 4;
    s.accel_m_s2 = {0, 0, 9.81};
    m.emplace_back(s);
  }
  core::SonarReading range;
  range.t_s = t;
  range.range_m = 1.5;
  range.valid = true;
  m.emplace_back(range);
  core::PoseReading pose;
  pose.t_s = t;
  pose.T_world_body = core::pose_from_xyz_ypr({2.0 * t, 0.1 * std::sin(t), 1.5}, 0.05 * t, 0, 0);
  m.emplace_back(pose);
  if (k % 10 == 0) {
    core::PointSet ps;
    ps.t_s = t;
    for (double y = -3; y <= 3; y += 0.2) ps.p_body.emplace_back(8.0 - 2.0 * t, y, 0.0);
    m.emplace_back(ps);
  }
  return m;
}

std::vector<StackOutput> fly(bool shuffled) {
  FlightStack stack(points_options(), library(), down_camera());
  MessageInbox inbox;
  std::mt19937 rng(7);
  std::vector<StackOutput> out;
  for (long k = 0; k < 150; ++k) {
    auto m = step_messages(k);
    if (shuffled) {
      // Another interleaving of the streams (each stream stays in time order): a stable sort
      // on a random key per kind.
      std::vector<int> key(9);
      for (auto& v : key) v = static_cast<int>(rng() % 100);
      std::stable_sort(m.begin(), m.end(), [&](const StackMessage& a, const StackMessage& b) {
        return key[kind_rank(a)] < key[kind_rank(b)];
      });
    }
    for (auto& msg : m) inbox.add(std::move(msg));
    out.push_back(inbox.step(k * 0.02, stack));
    EXPECT_EQ(inbox.pending(), 0u);
  }
  return out;
}

TEST(MessageInbox, TheInterleavingOfStreamsDoesNotChangeTheCommands) {
  const auto a = fly(false);
  const auto b = fly(true);
  ASSERT_EQ(a.size(), b.size());
  bool moved = false, turned = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].command.setpoint, b[i].command.setpoint) << "step " << i;
    EXPECT_EQ(a[i].command.yaw_rate_rad_s, b[i].command.yaw_rate_rad_s) << "step " << i;
    EXPECT_EQ(a[i].status.best, b[i].status.best);
    moved |= a[i].command.setpoint.x() > 0.5;
    turned |= a[i].command.yaw_rate_rad_s != 0.0;
  }
  EXPECT_TRUE(moved);
  EXPECT_TRUE(turned);  // the wall ahead makes it plan, not only cruise
}

TEST(MessageInbox, LaterMessagesWaitAndStampsAreWholeNanoseconds) {
  FlightStack stack(points_options(), library(), down_camera());
  MessageInbox inbox;
  inbox.add(ResetMessage{core::Pose::Identity(), 0.0});
  inbox.add(core::PoseReading{0.1 + 1e-12, core::Pose::Identity()});
  inbox.add(core::PoseReading{0.3, core::Pose::Identity()});
  EXPECT_THROW(inbox.add(StepMessage{0.1}), std::invalid_argument);
  const StackOutput out = inbox.step(0.1, stack);
  EXPECT_EQ(out.status.t_s, core::canonical_time(0.1));
  EXPECT_EQ(inbox.pending(), 1u);                  // the pose at 0.3 waits for its step
  EXPECT_NEAR(out.status.pose_age_s, 0.0, 1e-15);  // 0.1 + 1e-12 rounds to 0.1 exactly
  inbox.step(0.3, stack);
  EXPECT_EQ(inbox.pending(), 0u);
}

}  // namespace
}  // namespace thicket::stack

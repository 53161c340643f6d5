#include <gtest/gtest.h>

#include "app/shape_lock.hpp"

using namespace htetro;
using namespace htetro::fw;

namespace {

class ShapeLockTest : public ::testing::TestWithParam<uint8_t> {
 protected:
  ShapeLockTest() : table(default_lock_table()) { lock.reset(0); }
  LockTable table;
  ShapeLock lock;
  static constexpr uint32_t kTimeout = 2000000;
};

}  // namespace

TEST_P(ShapeLockTest, LocksWhenAllSwitchesCloseAndEnergisesItsMagnets) {
  const Shape s = static_cast<Shape>(GetParam());
  const LockEntry e = table.shape[GetParam()];
  lock.confirm(s, 100);
  EXPECT_EQ(lock.state(), LockState::Confirming);
  EXPECT_EQ(lock.magnets(), 0);
  // all but one switch: not yet
  const uint8_t lowest = static_cast<uint8_t>(e.switches & -e.switches);
  EXPECT_EQ(lock.update(static_cast<uint8_t>(e.switches & ~lowest), 1000, table, kTimeout), LockEvent::None);
  EXPECT_EQ(lock.update(e.switches, 2000, table, kTimeout), LockEvent::Locked);
  EXPECT_TRUE(lock.locked_in(s));
  EXPECT_EQ(lock.magnets(), e.magnets);
}

TEST_P(ShapeLockTest, TimesOutWhenSwitchesStayOpen) {
  lock.confirm(static_cast<Shape>(GetParam()), 0);
  EXPECT_EQ(lock.update(0, kTimeout, table, kTimeout), LockEvent::None);
  EXPECT_EQ(lock.update(0, kTimeout + 1, table, kTimeout), LockEvent::Timeout);
  EXPECT_EQ(lock.state(), LockState::Unlocked);
  EXPECT_EQ(lock.magnets(), 0);
}

TEST_P(ShapeLockTest, ASwitchOpeningWhileLockedIsLost) {
  const LockEntry e = table.shape[GetParam()];
  lock.confirm(static_cast<Shape>(GetParam()), 0);
  lock.update(e.switches, 10, table, kTimeout);
  const uint8_t highest = static_cast<uint8_t>(e.switches & 0x40 ? 0x40 : 0x20);
  EXPECT_EQ(lock.update(static_cast<uint8_t>(e.switches & ~highest), 20, table, kTimeout), LockEvent::Lost);
  EXPECT_EQ(lock.state(), LockState::Lost);
  EXPECT_EQ(lock.magnets(), e.magnets);                                      // magnets stay on
  EXPECT_EQ(lock.update(e.switches, 30, table, kTimeout), LockEvent::None);  // no self-healing
  lock.release();
  EXPECT_EQ(lock.state(), LockState::Unlocked);
  EXPECT_EQ(lock.magnets(), 0);
}

INSTANTIATE_TEST_SUITE_P(SevenShapes, ShapeLockTest, ::testing::Range<uint8_t>(0, kShapeCount));

TEST(LockTable, DefaultTableUsesThreeLockPointsPerShapeOnePerHinge) {
  const LockTable t = default_lock_table();
  for (uint8_t s = 0; s < kShapeCount; ++s) {
    EXPECT_EQ(__builtin_popcount(t.shape[s].magnets), 3) << int(s);
    EXPECT_EQ(__builtin_popcount(t.shape[s].magnets & 0x03), 1);  // block 1
    EXPECT_EQ(__builtin_popcount(t.shape[s].magnets & 0x1C), 1);  // block 3
    EXPECT_EQ(__builtin_popcount(t.shape[s].magnets & 0x60), 1);  // block 4
    EXPECT_EQ(t.shape[s].switches, t.shape[s].magnets);
  }
  EXPECT_EQ(t.shape[static_cast<uint8_t>(Shape::I)].magnets, 0x01 | 0x04 | 0x20);
  EXPECT_EQ(t.shape[static_cast<uint8_t>(Shape::T)].magnets, 0x02 | 0x08 | 0x40);
}

TEST(ShapeLock, ARequiredSwitchThatOpenedSinceTheLastUpdateIsLostEvenIfClosedAgain) {
  const LockTable table = default_lock_table();
  const LockEntry e = table.shape[static_cast<uint8_t>(Shape::I)];
  const uint8_t lowest = static_cast<uint8_t>(e.switches & -e.switches);
  ShapeLock lock;
  lock.reset(0);
  lock.confirm(Shape::I, 0);
  ASSERT_EQ(lock.update(e.switches, 1000, table, 2000000), LockEvent::Locked);
  // A switch that is not required may flicker.
  const uint8_t other = static_cast<uint8_t>(~e.switches & 0x7F);
  EXPECT_EQ(lock.update(e.switches, 2000, table, 2000000, other), LockEvent::None);
  EXPECT_TRUE(lock.locked_in(Shape::I));
  EXPECT_EQ(lock.update(e.switches, 3000, table, 2000000, lowest), LockEvent::Lost);
  EXPECT_EQ(lock.state(), LockState::Lost);
  EXPECT_EQ(lock.magnets(), e.magnets);  // magnets stay on
}

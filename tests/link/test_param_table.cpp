#include "htetro/link/param_table.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <set>
#include <string>

#include "htetro/link/param_binding.hpp"

namespace hl = htetro::link;
using hl::Error;

TEST(ParamTable, EveryIdHasNameUnitAndAConsistentRange) {
  std::set<std::string> names;
  size_t known = 0;
  for (uint8_t id = 0; id < hl::kParamIdLimit; ++id) {
    hl::ParamInfo info{};
    if (!hl::param_info(id, &info)) {
      EXPECT_EQ(hl::param_name(id), nullptr) << int(id);
      continue;
    }
    ++known;
    ASSERT_NE(hl::param_name(id), nullptr);
    ASSERT_NE(hl::param_unit(id), nullptr);
    names.insert(hl::param_name(id));
    EXPECT_LE(info.min, info.def) << hl::param_name(id);
    EXPECT_LE(info.def, info.max) << hl::param_name(id);
    uint8_t back = 255;
    ASSERT_TRUE(hl::param_from_name(hl::param_name(id), &back));
    EXPECT_EQ(back, id);
  }
  EXPECT_EQ(names.size(), known);
  EXPECT_EQ(known, 16u + 4u + 5u + 2u * htetro::kShapeCount);
}

TEST(ParamTable, IdsPastTheTableAreUnknown) {
  for (int id = hl::kParamIdLimit; id < 256; ++id) {
    hl::ParamInfo info{};
    EXPECT_FALSE(hl::param_info(static_cast<uint8_t>(id), &info));
    EXPECT_EQ(hl::param_name(static_cast<uint8_t>(id)), nullptr);
    EXPECT_EQ(hl::check_param_value(static_cast<uint8_t>(id), 0.0f), Error::UnknownParam);
  }
  uint8_t id = 0;
  EXPECT_FALSE(hl::param_from_name("no_such_param", &id));
}

TEST(ParamTable, DefaultsEqualRobotParams) {
  const htetro::RobotParams<float> p;
  for (uint8_t id = 0; id < hl::kRobotParamIds; ++id) {
    float v = 0.0f;
    hl::ParamInfo info{};
    ASSERT_TRUE(hl::param_info(id, &info));
    if (id == static_cast<uint8_t>(hl::ParamId::WatchdogTimeout)) {
      EXPECT_FALSE(hl::read_robot_param(p, id, &v));
      continue;
    }
    ASSERT_TRUE(hl::read_robot_param(p, id, &v)) << hl::param_name(id);
    EXPECT_EQ(v, info.def) << hl::param_name(id);
  }
}

// Guards against a RobotParams field added without a parameter id: every
// field of RobotParams must be reachable through exactly one id.
TEST(ParamTable, EveryRobotParamsFieldHasAnId) {
  htetro::RobotParams<float> p;
  std::set<const float*> fields;
  for (uint8_t id = 0; id < hl::kParamIdLimit; ++id) {
    const float* f = hl::robot_param_field(&p, id);
    if (f != nullptr) {
      EXPECT_TRUE(fields.insert(f).second) << "two ids for one field: " << int(id);
    }
  }
  EXPECT_EQ(fields.size(), sizeof(p) / sizeof(float));
}

TEST(ParamTable, CheckOrderUnknownNonFiniteReadOnlyRange) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(hl::check_param_value(0, nan), Error::NotFinite);  // read-only, but NaN is reported first
  EXPECT_EQ(hl::check_param_value(0, 0.25f), Error::ReadOnly);
  EXPECT_EQ(hl::check_param_value(3, 30.0f), Error::Ok);  // inclusive max
  EXPECT_EQ(hl::check_param_value(3, 30.001f), Error::OutOfRange);
  EXPECT_EQ(hl::check_param_value(3, 0.5f), Error::Ok);  // inclusive min
  EXPECT_EQ(hl::check_param_value(3, 0.49f), Error::OutOfRange);
}

TEST(ParamBinding, WriteChecksThenStores) {
  htetro::RobotParams<double> p;
  EXPECT_EQ(hl::write_robot_param(&p, static_cast<uint8_t>(hl::ParamId::SteerKp), 8.0f), Error::Ok);
  EXPECT_EQ(p.steer_kp, 8.0);
  EXPECT_EQ(hl::write_robot_param(&p, static_cast<uint8_t>(hl::ParamId::SteerKp), 80.0f), Error::OutOfRange);
  EXPECT_EQ(p.steer_kp, 8.0);
  EXPECT_EQ(hl::write_robot_param(&p, static_cast<uint8_t>(hl::ParamId::BlockSide), 0.3f), Error::ReadOnly);
  EXPECT_EQ(p.block_side, 0.25);
  EXPECT_EQ(hl::write_robot_param(&p, static_cast<uint8_t>(hl::ParamId::WatchdogTimeout), 0.5f),
            Error::UnknownParam);  // the firmware keeps the watchdog itself
}

TEST(ParamTable, IntegerParametersRejectFractions) {
  const uint8_t mask = static_cast<uint8_t>(hl::ParamId::LockSwitches) + 2;
  EXPECT_EQ(hl::check_param_value(mask, 0x7F), Error::Ok);
  EXPECT_EQ(hl::check_param_value(mask, 1.5f), Error::OutOfRange);
  EXPECT_EQ(hl::check_param_value(mask, 128.0f), Error::OutOfRange);
  EXPECT_EQ(hl::check_param_value(static_cast<uint8_t>(hl::ParamId::DebounceMs), 5.0f), Error::Ok);
  EXPECT_EQ(hl::check_param_value(static_cast<uint8_t>(hl::ParamId::DebounceMs), 5.5f), Error::OutOfRange);
  EXPECT_STREQ(hl::param_name(mask), "lock_switches_Z");
}

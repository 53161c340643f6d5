#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <set>
#include <string>

#include "htetro/link/param_binding.hpp"
#include "htetro/link/param_table.hpp"

namespace hl = htetro::link;
using hl::Error;

// The generated pieces of the one parameter list (htetro/param_list.hpp).

TEST(ParamTable, EveryIdHasAUniqueNameAUnitADocAndADefaultInsideItsRange) {
  std::set<std::string> names;
  size_t known = 0;
  for (uint8_t id = 0; id < hl::kParamIdLimit; ++id) {
    hl::ParamInfo info{};
    if (!hl::param_info(id, &info)) {
      EXPECT_EQ(hl::param_name(id), nullptr) << int(id);
      EXPECT_EQ(hl::param_unit(id), nullptr) << int(id);
      continue;
    }
    ++known;
    ASSERT_NE(hl::param_name(id), nullptr);
    ASSERT_NE(hl::param_unit(id), nullptr);
    ASSERT_NE(hl::param_doc(id), nullptr);
    EXPECT_GT(std::strlen(hl::param_doc(id)), 5u) << hl::param_name(id);
    EXPECT_TRUE(names.insert(hl::param_name(id)).second) << "duplicate name " << hl::param_name(id);
    EXPECT_LT(info.min, info.max) << hl::param_name(id);
    EXPECT_LE(info.min, info.def) << hl::param_name(id);
    EXPECT_LE(info.def, info.max) << hl::param_name(id);
    EXPECT_EQ(hl::param_default(static_cast<hl::ParamId>(id)), info.def) << hl::param_name(id);
    if (info.writable) {
      EXPECT_EQ(hl::check_param_value(id, info.def), Error::Ok) << hl::param_name(id);
    }
    uint8_t back = 255;
    ASSERT_TRUE(hl::param_from_name(hl::param_name(id), &back));
    EXPECT_EQ(back, id);
  }
  EXPECT_EQ(known, 17u + 1u + 4u + 6u + 1u /* telemetry_hz */ + 2u * htetro::kShapeCount);
}

// param_info reads a table (in flash on the AVR) through an id -> row map:
// every id's answer is its row of the list, field by field, and every id
// outside the rows is unknown.
TEST(ParamTable, InfoOfEveryIdIsItsRowOfTheList) {
  int known = 0;
  for (int id = 0; id < 256; ++id) {
    bool listed = false;
    hl::ParamInfo want{};
#define HTETRO_X(KIND, E, ID, N, U, MN, MX, DEF, W, I, F, S, DOC)                               \
  if (id >= (ID) && id < (ID) + HTETRO_PARAM_SPAN_##KIND) {                                     \
    EXPECT_FALSE(listed) << "id " << id << " in two rows";                                      \
    listed = true;                                                                              \
    want = {static_cast<float>(MN), static_cast<float>(MX), static_cast<float>(DEF), (W), (I)}; \
  }
    HTETRO_PARAM_LIST(HTETRO_X)
#undef HTETRO_X
    hl::ParamInfo got{};
    ASSERT_EQ(hl::param_info(static_cast<uint8_t>(id), &got), listed) << "id " << id;
    if (!listed) continue;
    ++known;
    EXPECT_EQ(got.min, want.min) << "id " << id;
    EXPECT_EQ(got.max, want.max) << "id " << id;
    EXPECT_EQ(got.def, want.def) << "id " << id;
    EXPECT_EQ(got.writable, want.writable) << "id " << id;
    EXPECT_EQ(got.integer, want.integer) << "id " << id;
  }
  EXPECT_EQ(known, 17 + 1 + 4 + 6 + 1 + 2 * htetro::kShapeCount);
}

// Wire compatibility: the ids of protocol version 2 never change. A renumbered
// or renamed row of param_list.hpp fails here.
TEST(ParamTable, TheWireIdsOfProtocol2AreUnchanged) {
  const std::pair<const char*, int> v2[] = {{"block_side", 0},
                                            {"wheel_radius", 1},
                                            {"wheel_to_centre", 2},
                                            {"wheel_rate_max", 3},
                                            {"steer_rate_max", 4},
                                            {"radius_max", 5},
                                            {"k_theta", 6},
                                            {"yaw_rate_max", 7},
                                            {"steer_kp", 8},
                                            {"steer_ki", 9},
                                            {"steer_kd", 10},
                                            {"steer_integral_max", 11},
                                            {"parallel_tolerance", 12},
                                            {"speed_epsilon", 13},
                                            {"watchdog_timeout", 14},
                                            {"steer_settle", 15},
                                            {"counts_per_motor_rev", 16},
                                            {"gear_ratio", 17},
                                            {"invert_left_mask", 18},
                                            {"invert_right_mask", 19},
                                            {"watchdog_ramp", 25},
                                            {"wheel_accel_max", 26},
                                            {"lock_timeout_ms", 27},
                                            {"debounce_ms", 28},
                                            {"serial_timeout_tenths", 29},
                                            {"lock_magnets_I", 32},
                                            {"lock_magnets_J", 38},
                                            {"lock_switches_I", 40},
                                            {"lock_switches_J", 46}};
  for (const auto& p : v2) {
    uint8_t id = 255;
    ASSERT_TRUE(hl::param_from_name(p.first, &id)) << p.first;
    EXPECT_EQ(id, p.second) << p.first;
  }
  // New in this list: flip_hysteresis on a free id.
  uint8_t id = 255;
  ASSERT_TRUE(hl::param_from_name("flip_hysteresis", &id));
  EXPECT_EQ(id, 20);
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

TEST(ParamTable, RobotParamsDefaultsEqualTheTableDefaults) {
  const htetro::RobotParams<float> p;
  const htetro::RobotParams<double> pd;
  size_t robot_rows = 0;
  for (uint8_t id = 0; id < hl::kParamIdLimit; ++id) {
    float v = 0.0f;
    hl::ParamInfo info{};
    if (!hl::param_info(id, &info) || !hl::read_robot_param(p, id, &v)) continue;
    ++robot_rows;
    EXPECT_EQ(v, info.def) << hl::param_name(id);
    ASSERT_TRUE(hl::read_robot_param(pd, id, &v));
    EXPECT_EQ(v, info.def) << hl::param_name(id);
  }
  EXPECT_EQ(robot_rows, 17u);
  EXPECT_NEAR(p.flip_hysteresis, 10.0 * 3.14159265358979 / 180.0, 1e-7);  // the former hard-coded 10 deg
}

// Every field of RobotParams is reachable through exactly one id.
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

TEST(ParamTable, LockFamiliesSpanOneIdPerShape) {
  for (uint8_t s = 0; s < htetro::kShapeCount; ++s) {
    const char letter = htetro::shape_letter(static_cast<htetro::Shape>(s));
    EXPECT_EQ(std::string(hl::param_name(static_cast<uint8_t>(32 + s))),
              std::string("lock_magnets_") + letter);
    EXPECT_EQ(std::string(hl::param_name(static_cast<uint8_t>(40 + s))),
              std::string("lock_switches_") + letter);
    EXPECT_STREQ(hl::param_unit(static_cast<uint8_t>(40 + s)), "mask");
  }
  hl::ParamInfo info{};
  EXPECT_FALSE(hl::param_info(39, &info));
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

#include "wtim/drivers/cia402_tpdo.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "wtim/constants.h"  // one pi for the tree

namespace wtim::drivers::cia402 {
namespace {

using wtim::kPi;
constexpr double kRpmToRadS = 2.0 * kPi / 60.0;

Scaling test_scaling() {
  Scaling s;
  s.rated_current_A = 10.0;
  s.rated_torque_Nm = 2.0;
  s.velocity_rad_s_per_unit = kRpmToRadS;  // 0x606C in rpm
  s.position_rad_per_unit = 2.0 * kPi / 4096.0;
  return s;
}

TEST(Cia402Tpdo, DefaultConfigIsValid) {
  ConfigError error;
  EXPECT_TRUE(validate(default_config(test_scaling()), error)) << error.field << ": " << error.reason;
}

TEST(Cia402Tpdo, DecodesHandBuiltTpdo1) {
  Decoder decoder(default_config(test_scaling()));
  // Node 5: statusword 0x0627 (operation enabled), velocity -1500 rpm
  // (0xFFFFFA24), current 250 per mille (0x00FA), all little-endian.
  const std::uint8_t bytes[8] = {0x27, 0x06, 0x24, 0xFA, 0xFF, 0xFF, 0xFA, 0x00};
  CanFrame f = make_classic_frame(0x185, bytes, 8);
  f.timestamp_ns = 42;
  Sample s;
  ASSERT_TRUE(decoder.decode(f, s).ok());
  EXPECT_EQ(s.node_id, 5);
  EXPECT_EQ(s.tpdo_index, 0);
  EXPECT_TRUE(s.has(kHasStatusword) && s.has(kHasVelocity) && s.has(kHasCurrent));
  EXPECT_FALSE(s.has(kHasTorque));
  EXPECT_EQ(s.statusword, 0x0627);
  EXPECT_EQ(drive_state(s.statusword), DriveState::kOperationEnabled);
  EXPECT_NEAR(s.motor_velocity_rad_s, -1500.0 * kRpmToRadS, 1e-12);
  EXPECT_NEAR(s.motor_current_A, 2.5, 1e-12);  // 250 per mille of 10 A
  EXPECT_EQ(s.timestamp_ns, 42);
}

TEST(Cia402Tpdo, TorqueAndPositionRoundTripThroughTpdo2) {
  const DecoderConfig config = default_config(test_scaling());
  Decoder decoder(config);
  const std::int64_t values[2] = {-125, 8192};  // -125 per mille, 2 turns
  const CanFrame f = encode_tpdo(config.tpdos[1], 9, values, 2);
  EXPECT_EQ(f.id, 0x289U);
  EXPECT_EQ(f.len, 6);
  Sample s;
  ASSERT_TRUE(decoder.decode(f, s).ok());
  EXPECT_EQ(s.tpdo_index, 1);
  EXPECT_NEAR(s.motor_torque_Nm, -0.25, 1e-12);
  EXPECT_NEAR(s.motor_position_rad, 4.0 * kPi, 1e-12);
}

TEST(Cia402Tpdo, CustomMappingSkipsUnknownObjectsByLength) {
  DecoderConfig config;
  config.scaling = test_scaling();
  config.num_tpdos = 1;
  TpdoMapping& m = config.tpdos[0];
  m.cob_id_base = 0x380;  // TPDO3
  m.num_objects = 3;
  m.objects[0] = {0x6061, 0, 8};  // modes of operation display: skipped
  m.objects[1] = {kTorqueActualIndex, 0, 16};
  m.objects[2] = {kVelocityActualIndex, 0, 32};
  ConfigError error;
  ASSERT_TRUE(validate(config, error)) << error.reason;
  Decoder decoder(config);
  const std::int64_t values[3] = {9, 500, 100};
  Sample s;
  ASSERT_TRUE(decoder.decode(encode_tpdo(m, 3, values, 3), s).ok());
  EXPECT_NEAR(s.motor_torque_Nm, 1.0, 1e-12);
  EXPECT_NEAR(s.motor_velocity_rad_s, 100.0 * kRpmToRadS, 1e-12);
  EXPECT_FALSE(s.has(kHasStatusword));
}

TEST(Cia402Tpdo, ValidateRejectsBadConfigs) {
  ConfigError error;
  DecoderConfig c = default_config(test_scaling());
  c.tpdos[0].objects[1].bit_length = 16;  // velocity actual is INTEGER32
  EXPECT_FALSE(validate(c, error));
  EXPECT_STREQ(error.field, "tpdo.objects.bit_length");
  c = default_config(test_scaling());
  c.tpdos[1].cob_id_base = c.tpdos[0].cob_id_base;
  EXPECT_FALSE(validate(c, error));
  c = default_config(test_scaling());
  c.scaling.rated_current_A = 0.0;
  EXPECT_FALSE(validate(c, error));
  EXPECT_STREQ(error.field, "cia402.rated_current_A");
  c = default_config(test_scaling());
  c.tpdos[0].num_objects = 5;
  c.tpdos[0].objects[3] = {kPositionActualIndex, 0, 32};
  c.tpdos[0].objects[4] = {kTorqueActualIndex, 0, 16};
  EXPECT_FALSE(validate(c, error)) << "more than 64 bits";
  c = default_config(test_scaling());
  c.num_tpdos = 0;
  EXPECT_FALSE(validate(c, error));
}

TEST(Cia402Tpdo, EveryApplicableRejectReasonIsCounted) {
  DecoderConfig config = default_config(test_scaling());
  config.node_mask = {std::uint64_t{1} << 5, 0};  // only node 5
  Decoder decoder(config);
  const std::int64_t tpdo1[3] = {0x0627, 100, 100};
  const CanFrame good = encode_tpdo(config.tpdos[0], 5, tpdo1, 3);
  Sample s;
  ASSERT_TRUE(decoder.decode(good, s).ok());
  auto expect_reject = [&](CanFrame f, RejectReason why) {
    const std::uint64_t before = decoder.rejects()[why];
    const DecodeStatus st = decoder.decode(f, s);
    EXPECT_EQ(st.reason, why) << reject_reason_name(why);
    EXPECT_EQ(decoder.rejects()[why], before + 1) << reject_reason_name(why);
  };
  CanFrame f = good;
  f.error = true;
  expect_reject(f, RejectReason::kErrorFrame);
  f = good;
  f.fd = true;
  expect_reject(f, RejectReason::kFdFrame);
  f = good;
  f.extended = true;
  expect_reject(f, RejectReason::kExtendedId);
  f = good;
  f.remote = true;
  expect_reject(f, RejectReason::kRemoteFrame);
  f = good;
  f.id = 0x186;
  expect_reject(f, RejectReason::kUnknownNode);
  f = good;
  f.id = 0x180;  // node 0
  expect_reject(f, RejectReason::kUnknownNode);
  f = good;
  f.id = 0x705;  // NMT heartbeat of node 5
  expect_reject(f, RejectReason::kUnknownCommand);
  f = good;
  f.len = 6;
  expect_reject(f, RejectReason::kWrongLength);
  const std::int64_t fast[3] = {0x0627, 100000, 100};  // 100000 rpm
  expect_reject(encode_tpdo(config.tpdos[0], 5, fast, 3), RejectReason::kOutOfRange);
  const std::int64_t overcurrent[3] = {0x0627, 0, 6000};  // 6x rated
  expect_reject(encode_tpdo(config.tpdos[0], 5, overcurrent, 3), RejectReason::kOutOfRange);
  EXPECT_EQ(decoder.accepted(), 1U);
  EXPECT_EQ(decoder.rejects()[RejectReason::kNotFinite], 0U) << "integers cannot be NaN";
}

TEST(Cia402Tpdo, DriveStateFromStatusword) {
  EXPECT_EQ(drive_state(0x0000), DriveState::kNotReadyToSwitchOn);
  EXPECT_EQ(drive_state(0x0040), DriveState::kSwitchOnDisabled);
  EXPECT_EQ(drive_state(0x0021), DriveState::kReadyToSwitchOn);
  EXPECT_EQ(drive_state(0x0023), DriveState::kSwitchedOn);
  EXPECT_EQ(drive_state(0x0237), DriveState::kOperationEnabled);
  EXPECT_EQ(drive_state(0x0007), DriveState::kQuickStopActive);
  EXPECT_EQ(drive_state(0x000F), DriveState::kFaultReactionActive);
  EXPECT_EQ(drive_state(0x0008), DriveState::kFault);
}

}  // namespace
}  // namespace wtim::drivers::cia402

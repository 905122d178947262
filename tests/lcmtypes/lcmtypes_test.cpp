// The generated message types: byte-exact round trips, refusal of foreign
// or short buffers, a log-file round trip, the ids shared with the C++ enums,
// and the rules of the .lcm files themselves.
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "wheel_state_log.h"
#include "wtim/attitude_t.hpp"
#include "wtim/body_rate_t.hpp"
#include "wtim/command_t.hpp"
#include "wtim/drawbar_t.hpp"
#include "wtim/drivers/bus_event.hpp"
#include "wtim/drivers/reject_reason.hpp"
#include "wtim/drivers/wheel_measurement.hpp"
#include "wtim/ground_speed_t.hpp"
#include "wtim/health_t.hpp"
#include "wtim/command_v1_t.hpp"
#include "wtim/health_v1_t.hpp"
#include "wtim/io/lcm_log.h"
#include "wtim/param_ids.hpp"
#include "wtim/params.h"
#include "wtim/sinkage_t.hpp"
#include "wtim/soil_estimate_t.hpp"
#include "wtim/soil_estimate_v1_t.hpp"
#include "wtim/traction_ff_v1_t.hpp"
#include "wtim/traction_ff_t.hpp"
#include "wtim/wheel_load_t.hpp"
#include "wtim/wheel_state_t.hpp"

namespace {

// ---- ids shared with C++ enums: a mismatch fails the build ----------------
// The parameter ids are generated from the parameter table (param_ids.hpp):
// every row has its id, in table order, under the table's path.
static_assert(wtim::param_id::kCount == wtim::kNumParams);
static_assert(wtim::param_id::PARAM_COHESION == static_cast<int>(wtim::Param::kCohesion));
static_assert(wtim::param_id::PARAM_FRICTION_ANGLE == static_cast<int>(wtim::Param::kFrictionAngle));
static_assert(wtim::param_id::PARAM_RUT_DEPTH_M == static_cast<int>(wtim::effect_param<wtim::Rut>(0)));
static_assert(wtim::param_id::PARAM_RIM_FRICTION_ANGLE == static_cast<int>(wtim::effect_param<wtim::RimFriction>(0)));
static_assert(wtim::soil_estimate_t::STATE_SIZE == 3 + wtim::soil_estimate_t::MAX_EXTRA_PARAMS);

static_assert(wtim::health_t::NUM_REJECT_REASONS >= static_cast<int>(wtim::drivers::kNumRejectReasons));
static_assert(wtim::health_t::BUS_ERROR_ACTIVE == static_cast<int>(wtim::drivers::BusState::kErrorActive));
static_assert(wtim::health_t::BUS_ERROR_WARNING == static_cast<int>(wtim::drivers::BusState::kErrorWarning));
static_assert(wtim::health_t::BUS_ERROR_PASSIVE == static_cast<int>(wtim::drivers::BusState::kErrorPassive));
static_assert(wtim::health_t::BUS_OFF == static_cast<int>(wtim::drivers::BusState::kBusOff));
static_assert(wtim::health_t::MAX_WHEELS == static_cast<int>(wtim::drivers::kMaxWheels));
static_assert(wtim::traction_ff_t::MAX_WHEELS == static_cast<int>(wtim::drivers::kMaxWheels));
static_assert(wtim::ground_speed_t::MAX_WHEELS == static_cast<int>(wtim::drivers::kMaxWheels));
static_assert(wtim::wheel_load_t::MAX_WHEELS == static_cast<int>(wtim::drivers::kMaxWheels));

// ---- byte-exact round trip of every type -----------------------------------

template <typename T>
class LcmTypeRoundTrip : public ::testing::Test {};

using AllTypes = ::testing::Types<wtim::wheel_state_t, wtim::soil_estimate_t, wtim::traction_ff_t, wtim::health_t,
                                  wtim::ground_speed_t, wtim::wheel_load_t, wtim::attitude_t, wtim::drawbar_t,
                                  wtim::sinkage_t, wtim::command_t, wtim::body_rate_t>;
// Names the typed tests after the LCM type ("wtim.health_t"); passing a
// generator also keeps clang's -Wgnu-zero-variadic-macro-arguments quiet.
struct LcmTypeNames {
  template <typename T>
  static std::string GetName(int) {
    return T::getTypeName();
  }
};
TYPED_TEST_SUITE(LcmTypeRoundTrip, AllTypes, LcmTypeNames);

// The fingerprint followed by random bytes is a valid encoding of any of
// these types (fixed-size fields only, no strings), so decode then encode
// must reproduce every byte: each field is read and written back unchanged.
template <typename T>
std::vector<std::uint8_t> random_encoding(std::mt19937& rng) {
  const int size = T().getEncodedSize();
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  const auto hash = static_cast<std::uint64_t>(T::getHash());
  for (int i = 0; i < 8; ++i) bytes[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(hash >> (56 - 8 * i));
  for (std::size_t i = 8; i < bytes.size(); ++i) bytes[i] = static_cast<std::uint8_t>(rng());
  return bytes;
}

TYPED_TEST(LcmTypeRoundTrip, DecodeThenEncodeIsByteExact) {
  std::mt19937 rng(1234);
  for (int trial = 0; trial < 20; ++trial) {
    const std::vector<std::uint8_t> in = random_encoding<TypeParam>(rng);
    TypeParam message;
    ASSERT_EQ(message.decode(in.data(), 0, static_cast<int>(in.size())), static_cast<int>(in.size()));
    EXPECT_EQ(message.getEncodedSize(), static_cast<int>(in.size())) << "fixed size: no variable-length field";
    std::vector<std::uint8_t> out(in.size());
    ASSERT_EQ(message.encode(out.data(), 0, static_cast<int>(out.size())), static_cast<int>(out.size()));
    EXPECT_EQ(in, out);
  }
}

TYPED_TEST(LcmTypeRoundTrip, RefusesForeignAndShortBuffers) {
  std::mt19937 rng(99);
  std::vector<std::uint8_t> bytes = random_encoding<TypeParam>(rng);
  TypeParam message;
  EXPECT_LT(message.decode(bytes.data(), 0, static_cast<int>(bytes.size()) - 1), 0) << "truncated";
  bytes[3] ^= 0x01U;  // another type's fingerprint
  EXPECT_LT(message.decode(bytes.data(), 0, static_cast<int>(bytes.size())), 0) << "wrong hash";
}

TYPED_TEST(LcmTypeRoundTrip, StartsWithUtime) {
  TypeParam message{};
  message.utime = 0x0123456789ABCDEFLL;
  std::vector<std::uint8_t> out(static_cast<std::size_t>(message.getEncodedSize()));
  ASSERT_GT(message.encode(out.data(), 0, static_cast<int>(out.size())), 0);
  // After the 8-byte fingerprint, the first field, big-endian.
  EXPECT_EQ(out[8], 0x01);
  EXPECT_EQ(out[15], 0xEF);
}

// ---- field-level round trips of the two richest messages -------------------

template <typename T>
T through_bytes(const T& in) {
  std::vector<std::uint8_t> buf(static_cast<std::size_t>(in.getEncodedSize()));
  EXPECT_EQ(in.encode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
  T out;
  EXPECT_EQ(out.decode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
  return out;
}

TEST(LcmTypes, SoilEstimateFieldsSurvive) {
  wtim::soil_estimate_t e{};
  e.utime = 1700000000000000LL;
  e.sequence = 77;
  e.cohesion_Pa = 850.0;
  e.friction_angle_rad = 0.52;
  e.shear_modulus_m = 0.018;
  e.num_extra_params = 2;
  e.extra_param_id[0] = wtim::param_id::PARAM_SINKAGE_EXPONENT;
  e.extra_param_value[0] = 1.1;
  e.extra_param_id[1] = wtim::param_id::PARAM_K_PHI;
  e.extra_param_value[1] = 1.5e6;
  for (int i = 0; i < 11; ++i) {
    for (int j = 0; j < 11; ++j) e.covariance[i][j] = i == j ? 1.0 + i : 0.01 * (i + j);
  }
  e.quality_flags = wtim::soil_estimate_t::QUALITY_CONVERGED;
  e.terrain_class_id = 3;
  e.terrain_class_confidence = 0.9;
  const wtim::soil_estimate_t back = through_bytes(e);
  EXPECT_EQ(back.sequence, 77);
  EXPECT_DOUBLE_EQ(back.cohesion_Pa, 850.0);
  EXPECT_EQ(back.extra_param_id[1], +wtim::param_id::PARAM_K_PHI);
  EXPECT_DOUBLE_EQ(back.extra_param_value[1], 1.5e6);
  EXPECT_DOUBLE_EQ(back.covariance[10][3], 0.13);
  EXPECT_DOUBLE_EQ(back.covariance[4][4], 5.0);
  EXPECT_EQ(back.terrain_class_id, 3);
}

TEST(LcmTypes, GeneratedParameterIdsFollowTheTable) {
  std::set<std::string> names;
  for (int i = 0; i < wtim::param_id::kCount; ++i) {
    const wtim::param_id::Entry& e = wtim::param_id::kAll[i];
    const wtim::ParamInfo& info = wtim::kParamInfo[static_cast<std::size_t>(i)];
    EXPECT_EQ(e.id, static_cast<int>(info.id));
    EXPECT_STREQ(e.path, info.path);
    EXPECT_TRUE(names.insert(e.name).second) << e.name;
    EXPECT_EQ(std::string(e.name).rfind("PARAM_", 0), 0u) << e.name;
    // The message carries SI: a degree key travels in rad.
    EXPECT_STREQ(e.si_unit, info.config_to_si == 1.0 ? info.unit : "rad") << e.path;
  }
}

// docs/interfaces.md lists the ids for readers without a build: the list
// must be the generated one, row for row.
TEST(LcmTypes, TheInterfacesDocumentListsTheGeneratedIds) {
  std::ifstream in(std::string(WTIM_SOURCE_DIR) + "/docs/interfaces.md");
  ASSERT_TRUE(in) << "docs/interfaces.md";
  const std::regex row(R"(\| (\d+) \| `(PARAM_\w+)` \| `([^`]+)` \|)");
  std::set<int> listed;
  std::string line;
  while (std::getline(in, line)) {
    for (std::sregex_iterator it(line.begin(), line.end(), row), end; it != end; ++it) {
      const int id = std::stoi((*it)[1].str());
      ASSERT_GE(id, 0);
      ASSERT_LT(id, wtim::param_id::kCount) << line;
      EXPECT_EQ((*it)[2].str(), wtim::param_id::kAll[id].name) << line;
      EXPECT_EQ((*it)[3].str(), wtim::param_id::kAll[id].path) << line;
      listed.insert(id);
    }
  }
  EXPECT_EQ(static_cast<int>(listed.size()), wtim::param_id::kCount) << "every id is listed once";
}

// LCM hashes fields, not constants or the struct's name: version 1 of
// soil_estimate_t (main at dbd2bca .. 2026-12-23) keeps its fingerprint as
// the legacy soil_estimate_v1_t.  A field change must change this test on
// purpose, with a legacy definition kept (docs/interfaces.md).
TEST(LcmTypes, SoilEstimateFingerprintsOfBothVersions) {
  EXPECT_EQ(static_cast<std::uint64_t>(wtim::soil_estimate_v1_t::getHash()), 0xc17ba0c30527499aULL);
  EXPECT_NE(wtim::soil_estimate_t::getHash(), wtim::soil_estimate_v1_t::getHash());
}

// soil_estimate_t gained covariance_kind and disagreeing_wheels (version 2).
// A log recorded with version 1 (tests/lcmtypes/data/soil_estimate_t_v1.lcmlog:
// three estimates of wtim-node --sim, written by the tree of 0bd43cc)
// decodes as the legacy type and is refused by the new one.
TEST(LcmTypes, ASoilEstimateLogRecordedBeforeVersion2DecodesAsTheLegacyType) {
  wtim::LcmLogReader log;
  std::string error;
  ASSERT_TRUE(log.open(std::string(WTIM_SOURCE_DIR) + "/tests/lcmtypes/data/soil_estimate_t_v1.lcmlog", &error))
      << error;
  wtim::LcmLogEvent e;
  int n = 0;
  while (log.next(&e)) {
    ASSERT_EQ(e.channel, "WTIM_SOIL_ESTIMATE");
    wtim::soil_estimate_v1_t old{};
    ASSERT_EQ(old.decode(e.data.data(), 0, static_cast<int>(e.data.size())), static_cast<int>(e.data.size()));
    EXPECT_EQ(old.sequence, 10 + n);
    EXPECT_GT(old.cohesion_Pa, 700.0);
    EXPECT_LT(old.cohesion_Pa, 900.0);
    wtim::soil_estimate_t now{};
    EXPECT_LT(now.decode(e.data.data(), 0, static_cast<int>(e.data.size())), 0) << "a version 1 event is not version 2";
    ++n;
  }
  EXPECT_EQ(n, 3);
}

// health_t gained the replay counters (version 2).  A log recorded with
// version 1 (tests/lcmtypes/data/health_t_v1.lcmlog, written by main at
// 93230da) decodes as the legacy health_v1_t, and is refused by health_t:
// the fingerprint did change, and the legacy type is what keeps the log.
TEST(LcmTypes, AHealthLogRecordedBeforeVersion2DecodesAsTheLegacyType) {
  wtim::LcmLogReader log;
  std::string error;
  ASSERT_TRUE(log.open(std::string(WTIM_SOURCE_DIR) + "/tests/lcmtypes/data/health_t_v1.lcmlog", &error)) << error;
  wtim::LcmLogEvent e;
  int n = 0;
  while (log.next(&e)) {
    ASSERT_EQ(e.channel, "WTIM_HEALTH");
    wtim::health_v1_t old{};
    ASSERT_EQ(old.decode(e.data.data(), 0, static_cast<int>(e.data.size())), static_cast<int>(e.data.size()));
    EXPECT_EQ(old.sequence, n + 1);
    EXPECT_EQ(old.can_frames_received, 1000 + n);
    EXPECT_EQ(old.num_wheels, 4);
    wtim::health_t now{};
    EXPECT_LT(now.decode(e.data.data(), 0, static_cast<int>(e.data.size())), 0) << "a version 1 event is not a health_t";
    ++n;
  }
  EXPECT_EQ(n, 3);
  EXPECT_NE(wtim::health_t::getHash(), wtim::health_v1_t::getHash());
}

// traction_ff_t gained the sigmas, the load and source_utime of the fast
// path, and command_t COMMAND_SET_TARGET_SLIP (version 2).  Logs recorded
// with version 1 (tests/lcmtypes/data/traction_ff_t_v1.lcmlog: wtim-node
// --sim; command_t_v1.lcmlog: three COMMAND_SET_PRIOR_CLASS; both written by
// main at df450d5) decode as the legacy types and are refused by the new ones.
TEST(LcmTypes, FeedForwardAndCommandLogsRecordedBeforeVersion2DecodeAsTheLegacyTypes) {
  const auto read = [](const std::string& file, const std::string& channel, const auto& check) {
    wtim::LcmLogReader log;
    std::string error;
    EXPECT_TRUE(log.open(std::string(WTIM_SOURCE_DIR) + "/tests/lcmtypes/data/" + file, &error)) << error;
    wtim::LcmLogEvent e;
    int n = 0;
    while (log.next(&e)) {
      EXPECT_EQ(e.channel, channel);
      check(e, n++);
    }
    return n;
  };
  const int ff = read("traction_ff_t_v1.lcmlog", "WTIM_TRACTION_FF", [](const wtim::LcmLogEvent& e, int n) {
    wtim::traction_ff_v1_t old{};
    ASSERT_EQ(old.decode(e.data.data(), 0, static_cast<int>(e.data.size())), static_cast<int>(e.data.size()));
    EXPECT_EQ(old.sequence, 5 + n);
    EXPECT_EQ(old.num_wheels, 4);
    EXPECT_TRUE(old.valid[0]);
    EXPECT_GT(old.optimal_slip[0], 0.0);
    wtim::traction_ff_t now{};
    EXPECT_LT(now.decode(e.data.data(), 0, static_cast<int>(e.data.size())), 0) << "a version 1 event is not version 2";
  });
  EXPECT_EQ(ff, 3);
  const int commands = read("command_t_v1.lcmlog", "WTIM_COMMAND", [](const wtim::LcmLogEvent& e, int n) {
    wtim::command_v1_t old{};
    ASSERT_EQ(old.decode(e.data.data(), 0, static_cast<int>(e.data.size())), static_cast<int>(e.data.size()));
    EXPECT_EQ(old.command_id, 40 + n);
    EXPECT_EQ(old.command, +wtim::command_v1_t::COMMAND_SET_PRIOR_CLASS);  // + : a value, not an ODR-use
    wtim::command_t now{};
    EXPECT_LT(now.decode(e.data.data(), 0, static_cast<int>(e.data.size())), 0) << "a version 1 event is not version 2";
  });
  EXPECT_EQ(commands, 3);
  EXPECT_NE(wtim::traction_ff_t::getHash(), wtim::traction_ff_v1_t::getHash());
  EXPECT_NE(wtim::command_t::getHash(), wtim::command_v1_t::getHash());
}

TEST(LcmTypes, HealthCarriesRejectCountersByReason) {
  wtim::health_t h{};  // lcm-gen types do not initialize their members: value-initialize
  h.utime = 1;
  h.can_bus_state = wtim::health_t::BUS_OFF;
  for (std::size_t r = 0; r < wtim::drivers::kNumRejectReasons; ++r) h.can_rejected[r] = static_cast<int64_t>(100 + r);
  h.num_wheels = 4;
  h.wheel_stale[2] = 1;
  const wtim::health_t back = through_bytes(h);
  // lcm-gen 1.3 declares constants in-class without a definition: ODR-using
  // them (EXPECT_EQ binds references) does not link, so copy them first.
  EXPECT_EQ(back.can_bus_state, +wtim::health_t::BUS_OFF);
  EXPECT_EQ(back.can_rejected[static_cast<int>(wtim::drivers::RejectReason::kNotFinite)], 107);
  EXPECT_EQ(back.wheel_stale[2], 1);
  EXPECT_EQ(back.wheel_stale[1], 0);
}

// ---- lcm::LogFile, as lcm-logger writes and the node's tests read ----------

TEST(LcmTypes, LogFileRoundTrip) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("wtim_lcmtypes_" + std::to_string(::getpid()) + ".lcmlog")).string();
  ASSERT_TRUE(wtim::test::write_wheel_state_log(path, 3));
  lcm::LogFile log(path, "r");
  ASSERT_TRUE(log.good());
  int n = 0;
  while (const lcm::LogEvent* event = log.readNextEvent()) {
    EXPECT_EQ(event->channel, "WTIM_WHEEL_STATE");
    wtim::wheel_state_t w;
    ASSERT_EQ(w.decode(event->data, 0, event->datalen), event->datalen);
    EXPECT_EQ(w.wheel_index, n);
    EXPECT_DOUBLE_EQ(w.wheel_torque_Nm, 1.5 * n);
    ++n;
  }
  EXPECT_EQ(n, 3);
  std::filesystem::remove(path);
}

// ---- rules of the .lcm sources ---------------------------------------------

std::string strip_comments(const std::string& text) {
  return std::regex_replace(std::regex_replace(text, std::regex("//[^\n]*"), ""), std::regex("/\\*[\\s\\S]*?\\*/"), "");
}

TEST(LcmSources, EveryMessageStartsWithUtimeAndIsFixedSize) {
  const std::filesystem::path dir = std::filesystem::path(WTIM_LCM_DIR);
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".lcm") continue;
    ++files;
    SCOPED_TRACE(entry.path().filename().string());
    std::ifstream in(entry.path());
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string code = strip_comments(ss.str());
    EXPECT_TRUE(std::regex_search(code, std::regex("^\\s*package\\s+wtim\\s*;"))) << "package wtim";
    std::smatch m;
    ASSERT_TRUE(std::regex_search(code, m, std::regex("struct\\s+(\\w+)\\s*\\{([\\s\\S]*)\\}")));
    EXPECT_EQ(m[1].str(), entry.path().stem().string()) << "file named after its struct";
    // The first field (not a const) is int64_t utime.
    std::string body = m[2].str();
    std::stringstream fields(body);
    std::string decl;
    std::string first;
    while (std::getline(fields, decl, ';')) {
      decl = std::regex_replace(decl, std::regex("^\\s+|\\s+$"), "");
      if (decl.empty() || decl.rfind("const", 0) == 0) continue;
      if (first.empty()) first = decl;
      EXPECT_EQ(decl.find("string"), std::string::npos) << "no strings: " << decl;
      std::smatch dim;
      std::string rest = decl;
      while (std::regex_search(rest, dim, std::regex("\\[([^\\]]*)\\]"))) {
        EXPECT_TRUE(std::regex_match(dim[1].str(), std::regex("\\s*[0-9]+\\s*"))) << "fixed-size array: " << decl;
        rest = dim.suffix();
      }
    }
    EXPECT_TRUE(std::regex_match(first, std::regex("int64_t\\s+utime"))) << "first field: " << first;
  }
  EXPECT_EQ(files, 11);
}

}  // namespace

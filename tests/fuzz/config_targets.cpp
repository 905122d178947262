// The model config's target: TOML text through ConfigReader and
// read_model_config, as `wtim --config` and the node read it.
#include <cmath>
#include <cstring>
#include <string>

#include "fuzz_targets.hpp"
#include "promise.hpp"
#include "wtim/config/model_config.h"
#include "wtim/evaluator.h"

namespace wtim::fuzz {
namespace {

// A few states across the model's range: shallow and deep, driving and skid.
constexpr double kSinkageFractions[] = {0.05, 0.4};  ///< of the wheel radius
constexpr double kSlips[] = {-0.5, 0.3};
constexpr double kSlipAngleRad = 8.0 * kDegToRad;

}  // namespace

// Every input is either a config that the evaluator accepts, with no NaN in
// any wrench it reports as ok, or a ConfigError with a message; any other
// exception escapes and libFuzzer reports it.
int model_config(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  ModelConfig config;
  try {
    const ConfigReader reader = ConfigReader::from_string(text, "fuzz.toml");
    config = read_model_config(reader);
    reader.reject_unknown();
  } catch (const ConfigError& e) {
    WTIM_FUZZ_REQUIRE(std::strncmp(e.what(), "fuzz.toml", std::strlen("fuzz.toml")) == 0);
    return 0;
  }
  WTIM_FUZZ_REQUIRE(validate_params(config.params, config.options).ok());
  for (const double fraction : kSinkageFractions) {
    for (const double slip : kSlips) {
      WheelOutput<double> out;
      const Status st = evaluate_at_sinkage(config.params, config.options, fraction * config.params.radius_m(), slip,
                                            kSlipAngleRad, &out);
      if (st.ok()) {
        WTIM_FUZZ_REQUIRE(detail::all_finite(out));
      } else {
        WTIM_FUZZ_REQUIRE(std::strlen(st.field) > 0 && std::strlen(st.reason) > 0);
      }
    }
  }
  return 0;
}

}  // namespace wtim::fuzz

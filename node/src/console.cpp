#include "wtim/node/console.h"

#include <array>
#include <exception>

#include "wtim/estimator/soil_library.h"
#include "wtim/soil_estimate_t.hpp"

namespace wtim::node {

namespace {

struct FlagName {
  std::int32_t bit;
  const char* words;
};

// One row per soil_estimate_t::QUALITY_* constant.
constexpr std::array<FlagName, 6> kFlagNames = {{
    {soil_estimate_t::QUALITY_CONVERGED, "converged"},
    {soil_estimate_t::QUALITY_LOW_EXCITATION, "low excitation"},
    {soil_estimate_t::QUALITY_WHEEL_DISAGREES, "wheel disagrees"},
    {soil_estimate_t::QUALITY_STALE_INPUT, "stale input"},
    {soil_estimate_t::QUALITY_RESET, "reset"},
    {soil_estimate_t::QUALITY_AT_BOUND, "at bound"},
}};

/// "wheel 3 disagrees", "wheels 0 and 2 disagree", "wheels 0, 1 and 3 disagree";
/// the bare words when the mask is empty.
std::string disagreeing_words(std::int32_t mask) {
  std::string list;
  int n = 0, last = -1;
  for (int w = 0; w < 31; ++w) {
    if ((mask & (std::int32_t{1} << w)) == 0) continue;
    if (last >= 0) list += (n > 1 ? ", " : "") + std::to_string(last);
    last = w;
    ++n;
  }
  if (n == 0) return "wheel disagrees";
  if (n == 1) return "wheel " + std::to_string(last) + " disagrees";
  return "wheels " + list + " and " + std::to_string(last) + " disagree";
}

}  // namespace

std::string describe_quality_flags(std::int32_t flags, std::int32_t disagreeing_wheels) {
  std::string out;
  auto add = [&out](const std::string& w) { out += (out.empty() ? "" : ", ") + w; };
  std::int32_t known = 0;
  for (const FlagName& f : kFlagNames) {
    known |= f.bit;
    if ((flags & f.bit) == 0) continue;
    add(f.bit == soil_estimate_t::QUALITY_WHEEL_DISAGREES ? disagreeing_words(disagreeing_wheels) : f.words);
  }
  for (int bit = 0; bit < 31; ++bit) {
    const std::int32_t b = std::int32_t{1} << bit;
    if ((flags & b) != 0 && (known & b) == 0) add("bit " + std::to_string(bit));
  }
  return out.empty() ? "none" : out;
}

ClassNames::ClassNames(const std::string& library_path) {
  try {
    const estimator::SoilLibrary library = estimator::SoilLibrary::load(library_path);
    for (const estimator::SoilClass& c : library.classes()) names_[c.number] = c.id;
  } catch (const std::exception&) {
    // The classifier reports a library it cannot read; here a class is then its number.
  }
}

std::string ClassNames::of(std::int32_t number) const {
  if (number < 0) return "unknown";
  const auto it = names_.find(number);
  return it != names_.end() ? it->second : std::to_string(number);
}

}  // namespace wtim::node

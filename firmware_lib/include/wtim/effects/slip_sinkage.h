// Slip sinkage: the sinkage exponent grows with slip, n = n0 + n1 s, so that a
// slipping wheel digs in deeper than the static pressure-sinkage law says.
#pragma once

#include "wtim/effects/effect.h"

namespace wtim {

struct SlipSinkage : EffectBase {
  static constexpr const char* kName = "slip_sinkage";
  static constexpr ActsOn kActsOn = ActsOn::kNormalStress;
  static constexpr const char* kDescription = "sinkage exponent n = n0 + n1 s: slip-induced sinkage";
  static constexpr const char* kSource =
      "L. Ding et al., HIT: slip-dependent sinkage exponent for lunar rover wheels (J. Terramechanics, 2011)";
  static constexpr std::array<EffectParam, 1> kParams = {{
      // Ding et al. report n1 > 0 (slip digs the wheel in); a negative n1 fits
      // but says the model lacks something else.
      {"effects.slip_sinkage.n1", "-", 1.0, 0.0, {-0.9, 2.0}, {0.0, 1.5}, {0.5, 1.0}, kNoAccuracyTarget},
  }};

  template <typename T>
  static void adjust_sinkage_exponent(const T* q, const T& slip, T* n) {
    *n += q[0] * slip;
  }
};

}  // namespace wtim

// The registered effect modules.  Their order fixes their parameters' indices
// (after the core parameters) and their bit in ModelOptions::effects:
// append, never reorder.  An effect is its header, its #include here and its
// entry in RegisteredEffects; its parameters' rows, LCM ids, config keys and
// lab entry follow from its kParams (params.h, lcmtypes/param_ids).
#pragma once

#include <array>
#include <cstdint>

#include "wtim/effects/drivetrain_friction.h"
#include "wtim/effects/front_bulldozing.h"
#include "wtim/effects/rim_friction.h"
#include "wtim/effects/rut.h"
#include "wtim/effects/slip_sinkage.h"
#include "wtim/effects/trench_bulldozing.h"

namespace wtim {

template <typename... Effects>
struct EffectList {
  static constexpr int kCount = sizeof...(Effects);
  static constexpr int kNumParams = (0 + ... + static_cast<int>(Effects::kParams.size()));
  static_assert(kCount <= 32, "ModelOptions::effects is a 32-bit mask");

  /// Calls f(Effect{}, index, offset of its first parameter among the effects') per effect, in order.
  template <typename F>
  static constexpr void for_each(F&& f) {
    int index = 0, offset = 0;
    (f_one<Effects>(f, index, offset), ...);
  }

 private:
  template <typename E, typename F>
  static constexpr void f_one(F& f, int& index, int& offset) {
    f(E{}, index, offset);
    ++index;
    offset += static_cast<int>(E::kParams.size());
  }
};

using RegisteredEffects =
    EffectList<SlipSinkage, DrivetrainFriction, FrontBulldozing, TrenchBulldozing, RimFriction, Rut>;

}  // namespace wtim

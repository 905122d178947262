// Rut: the wheel runs in a rut or trench whose floor lies depth_m below the
// surface that sinkage is measured from (the rut of an earlier pass, a soil
// bin's levelled reference, a sinkage sensor zeroed on the undisturbed
// surface).  The soil under the wheel starts at the rut's floor, so
//   measured sinkage = depth_m + contact sinkage,
// and eq 10-12 and 16 see the contact sinkage only.  A contact-geometry
// effect: it moves the surface, not a stress.
#pragma once

#include "wtim/effects/effect.h"

namespace wtim {

struct Rut : EffectBase {
  static constexpr const char* kName = "rut";
  static constexpr ActsOn kActsOn = ActsOn::kContactGeometry;
  static constexpr const char* kDescription =
      "measured sinkage = rut depth + contact sinkage: the wheel runs in a rut below the reference surface";
  static constexpr const char* kSource =
      "the rut of a previous pass under repetitive loading, J. Y. Wong, Theory of Ground Vehicles, 4th ed., ch. 2";
  // A negative depth is a contact surface above the reference (a sensor
  // zeroed low): it fits, but is not a rut.
  static constexpr std::array<EffectParam, 1> kParams = {{
      {"effects.rut.depth_m", "m", 1.0, 0.0, {-0.05, 0.1}, {0.0, 0.05}, {0.005, 1.0}, kNoAccuracyTarget},
  }};

  template <typename T>
  static void adjust_contact_surface(const T* q, const GeometryContext<T>& /*ctx*/, ContactSurface<T>* s) {
    s->depth_m += q[0];
  }
};

}  // namespace wtim

// Applying the enabled effect modules at their points of action.
#pragma once

#include "wtim/params.h"
#include "wtim/scalar_math.h"

namespace wtim {

/// Calls f(effect, q) for each enabled effect, q being its parameter slice.
template <typename T, typename F>
void for_each_enabled_effect(const Params<T>& p, const ModelOptions& opt, F&& f) {
  RegisteredEffects::for_each([&](auto effect, int index, int offset) {
    if (opt.effect_enabled(index)) f(effect, p.values.data() + kNumCoreParams + offset);
  });
}

/// The sinkage exponent after the normal-stress effects (e.g. slip sinkage).
template <typename T>
T effective_sinkage_exponent(const Params<T>& p, const ModelOptions& opt, const T& slip) {
  T n = p.sinkage_exponent();
  for_each_enabled_effect(p, opt,
                          [&](auto effect, const T* q) { decltype(effect)::adjust_sinkage_exponent(q, slip, &n); });
  return n;
}

/// True when an enabled effect acts at each point of the rim: the stress
/// appliers below are then called per point, and skipped otherwise.
inline bool any_pointwise_stress_effect(const ModelOptions& opt) {
  bool any = false;
  RegisteredEffects::for_each([&](auto effect, int index, int /*offset*/) {
    constexpr ActsOn where = decltype(effect)::kActsOn;
    if (where == ActsOn::kNormalStress || where == ActsOn::kShearStress) any = any || opt.effect_enabled(index);
  });
  return any;
}

/// The contact surface after the contact-geometry effects (e.g. a rut).
template <typename T>
ContactSurface<T> contact_surface(const Params<T>& p, const ModelOptions& opt, const T& slip) {
  ContactSurface<T> surface{zero_like(slip)};
  const GeometryContext<T> ctx{p.radius_m(), p.width_m(), slip};
  for_each_enabled_effect(
      p, opt, [&](auto effect, const T* q) { decltype(effect)::adjust_contact_surface(q, ctx, &surface); });
  return surface;
}

/// The normal stress at one point after the pointwise normal-stress effects.
template <typename T>
void apply_normal_stress_effects(const Params<T>& p, const ModelOptions& opt, const StressContext<T>& at,
                                 T* normal_Pa) {
  for_each_enabled_effect(
      p, opt, [&](auto effect, const T* q) { decltype(effect)::adjust_normal_stress(q, at, normal_Pa); });
}

/// The shear stress at one point after the shear-stress effects.
template <typename T>
void apply_shear_stress_effects(const Params<T>& p, const ModelOptions& opt, const StressContext<T>& at,
                                const T& normal_Pa, T* tangential_Pa, T* lateral_Pa) {
  for_each_enabled_effect(p, opt, [&](auto effect, const T* q) {
    decltype(effect)::adjust_shear_stress(q, at, normal_Pa, tangential_Pa, lateral_Pa);
  });
}

/// The soil wrench after the wrench effects (e.g. front bulldozing).
template <typename T>
void add_effect_wrenches(const Params<T>& p, const ModelOptions& opt, const WrenchContext<T>& ctx, Wrench<T>* w) {
  for_each_enabled_effect(p, opt, [&](auto effect, const T* q) { decltype(effect)::add_wrench(q, ctx, w); });
}

}  // namespace wtim

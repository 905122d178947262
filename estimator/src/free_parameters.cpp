#include "wtim/estimator/free_parameters.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace wtim::estimator {

namespace {
struct ShortForm {
  const char* name;
  Param id;
};
constexpr std::array<ShortForm, 4> kShortForms = {{{"c", Param::kCohesion},
                                                   {"phi", Param::kFrictionAngle},
                                                   {"K", Param::kShearModulus},
                                                   {"K_w", Param::kPeakShearDisplacement}}};

std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  const auto e = s.find_last_not_of(" \t");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}
}  // namespace

Bounds physical_bounds(Param id) {
  switch (id) {
    case Param::kCohesion:
      return {0.0, 1.0e5};  // dry sand .. stiff clay
    case Param::kFrictionAngle:
      return {1.0 * kDegToRad, 60.0 * kDegToRad};
    case Param::kSinkageExponent:
      return {0.2, 2.0};
    case Param::kKc:
      return {-1.0e6, 1.0e7};  // Wong lists negative k_c
    case Param::kKphi:
      return {1.0e3, 1.0e9};
    case Param::kKcReece:
      return {-1.0e3, 1.0e4};
    case Param::kKphiReece:
      return {-1.0e3, 1.0e5};
    case Param::kUnitWeight:
      return {0.0, 3.0e4};
    case Param::kShearModulus:
    case Param::kPeakShearDisplacement:
    case Param::kShearModulusTangential:
    case Param::kShearModulusLateral:
    case Param::kPeakShearDisplacementTangential:
    case Param::kPeakShearDisplacementLateral:
      return {2.0e-4, 0.2};  // 0.2 mm .. 20 cm
    case Param::kResidualShearRatio:
      return {0.05, 1.0};
    case Param::kRadius:
      return {0.01, 2.0};
    case Param::kWidth:
      return {0.01, 2.0};
    case Param::kGrouserHeight:
      return {0.0, 0.1};
    case Param::kGrouserAreaRatio:
      return {0.0, 1.0};
    case Param::kThetaMA0:
    case Param::kThetaMA1:
      return {-1.0, 1.0};
    case Param::kExitB0:
    case Param::kExitB1:
      return {-1.0, 1.0};
    case Param::kRutLambda0:
    case Param::kRutLambda1:
      return {-2.0, 2.0};
    case Param::kCount:
      break;
  }
  if (const EffectParam* e = effect_param_spec(id)) return {e->lower, e->upper};  // the module's own bounds
  return {-1e30, 1e30};
}

bool resolve_param_name(const std::string& name, Param* out) {
  for (const ShortForm& s : kShortForms) {
    if (name == s.name) {
      *out = s.id;
      return true;
    }
  }
  return find_param(name.c_str(), out);
}

FreeParameters FreeParameters::of(const std::vector<Param>& ids, const std::string& what) {
  if (ids.empty()) throw std::invalid_argument(what + ": no parameter named");
  if (static_cast<int>(ids.size()) > kMaxFreeParams) {
    throw std::invalid_argument(what + ": at most " + std::to_string(kMaxFreeParams) + " parameters, got " +
                                std::to_string(ids.size()));
  }
  FreeParameters f;
  for (Param p : ids) {
    if (f.index_of(p) >= 0) {
      throw std::invalid_argument(what + ": '" + param_info(p).path + "' is named twice");
    }
    f.ids_.push_back(p);
  }
  return f;
}

FreeParameters FreeParameters::parse(const std::string& list, const std::string& what) {
  std::vector<Param> ids;
  const std::string whole = trimmed(list);
  if (!whole.empty() && whole.back() == ',') {  // getline yields no empty last item
    throw std::invalid_argument(what + ": empty item at the end of '" + list + "' (a list such as c,phi,K)");
  }
  std::istringstream in(list);
  std::string item;
  while (std::getline(in, item, ',')) {
    const std::string name = trimmed(item);
    if (name.empty()) {
      throw std::invalid_argument(what + ": empty item in '" + list +
                                  "' (a list such as c,phi,K; two commas, or one at an end, leave an item empty)");
    }
    Param p;
    if (!resolve_param_name(name, &p)) {
      throw std::invalid_argument(what + ": unknown parameter '" + name +
                                  "' (use c, phi, K or a dotted config path such as soil.cohesion)");
    }
    ids.push_back(p);
  }
  return of(ids, what);
}

int FreeParameters::index_of(Param p) const {
  const auto it = std::find(ids_.begin(), ids_.end(), p);
  return it == ids_.end() ? -1 : static_cast<int>(it - ids_.begin());
}

}  // namespace wtim::estimator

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
// The soil's symbols as the paper writes them, besides the dotted paths; the
// pressure-sinkage ones too (`--free k_c` was refused).
constexpr std::array<ShortForm, 7> kShortForms = {{{"c", Param::kCohesion},
                                                   {"phi", Param::kFrictionAngle},
                                                   {"K", Param::kShearModulus},
                                                   {"K_w", Param::kPeakShearDisplacement},
                                                   {"n", Param::kSinkageExponent},
                                                   {"k_c", Param::kKc},
                                                   {"k_phi", Param::kKphi}}};

std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  const auto e = s.find_last_not_of(" \t");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}
}  // namespace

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
                                  "' (use c, phi, K, K_w, n, k_c, k_phi or a dotted config path such as soil.cohesion)");
    }
    ids.push_back(p);
  }
  return of(ids, what);
}

namespace {
/// Whether item (a name, or a prefix ending in ".*") names parameter `id`.
bool names(const std::string& item, Param id) {
  const std::string path = param_info(id).path;
  if (item.size() >= 2 && item.compare(item.size() - 2, 2, ".*") == 0) {
    const std::string prefix = item.substr(0, item.size() - 1);  // keeps the dot
    return path.compare(0, prefix.size(), prefix) == 0;
  }
  Param named;
  return resolve_param_name(item, &named) && named == id;
}

std::string free_list(const FreeParameters& free) {
  std::string out;
  for (int i = 0; i < free.size(); ++i) out += (i > 0 ? ", " : "") + std::string(free.path(i));
  return out;
}
}  // namespace

FreeParameters select_free(const FreeParameters& free, const std::string& patterns, const std::string& what) {
  std::vector<bool> chosen(static_cast<std::size_t>(free.size()), false);
  std::istringstream in(patterns);
  std::string item;
  bool any_item = false;
  while (std::getline(in, item, ',')) {
    const std::string name = trimmed(item);
    if (name.empty()) throw std::invalid_argument(what + ": empty item in '" + patterns + "'");
    any_item = true;
    bool matched = false;
    for (int i = 0; i < free.size(); ++i) {
      if (!names(name, free.id(i))) continue;
      chosen[static_cast<std::size_t>(i)] = true;
      matched = true;
    }
    if (!matched) {
      throw std::invalid_argument(what + ": '" + name + "' names none of the free parameters (" + free_list(free) +
                                  "; a name, a dotted path or a prefix such as soil.*)");
    }
  }
  if (!any_item) throw std::invalid_argument(what + ": no parameter named (e.g. soil.*)");
  std::vector<Param> ids;
  for (int i = 0; i < free.size(); ++i) {
    if (chosen[static_cast<std::size_t>(i)]) ids.push_back(free.id(i));
  }
  return FreeParameters::of(ids, what);
}

int FreeParameters::index_of(Param p) const {
  const auto it = std::find(ids_.begin(), ids_.end(), p);
  return it == ids_.end() ? -1 : static_cast<int>(it - ids_.begin());
}

}  // namespace wtim::estimator

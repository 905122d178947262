#include "wtim/config/hardware_facts.h"

#include <string>

namespace wtim {

std::vector<const HardwareFact*> read_hardware_facts(const ConfigReader& reader) {
  std::vector<const HardwareFact*> out;
  for (const HardwareFact& f : kHardwareFacts) {
    if (reader.boolean_or(std::string("hardware.") + f.key, false)) out.push_back(&f);
  }
  return out;
}

}  // namespace wtim

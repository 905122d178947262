#include "wtim/node/channel_names.h"

#include <cctype>

namespace wtim::node {

ChannelNames::ChannelNames() {
  for (const LcmChannelInfo& c : kLcmChannelInfo) names_[static_cast<std::size_t>(c.id)] = c.default_name;
}

ChannelNames read_channel_names(const ConfigReader& r) {
  ChannelNames names;
  for (const LcmChannelInfo& c : kLcmChannelInfo) {
    const std::string key = std::string("channels.") + c.key;
    if (const auto name = r.optional_string(key)) {
      if (name->empty()) r.fail(key, "must name an LCM channel, got \"\"");
      // LCM subscribes by regular expression: letters, digits and '_' only,
      // so that a name means itself (a '.' in one would match any character).
      for (char ch : *name) {
        if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_')) {
          r.fail(key, "= \"" + *name + "\" may hold only letters, digits and '_' (LCM subscribes by regular expression)");
        }
      }
      names.set(c.id, *name);
    }
  }
  for (std::size_t i = 0; i < kNumLcmChannels; ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (names.of(kLcmChannelInfo[i].id) == names.of(kLcmChannelInfo[j].id)) {
        r.fail(std::string("channels.") + kLcmChannelInfo[i].key,
               "= \"" + names.of(kLcmChannelInfo[i].id) + "\" is also channels." + kLcmChannelInfo[j].key);
      }
    }
  }
  return names;
}

}  // namespace wtim::node

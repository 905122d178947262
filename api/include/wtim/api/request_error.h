// A request the caller got wrong (an unknown start name or candidate, a
// start that makes the model invalid).  The message begins with the
// argument's name as the caller spells it ("--start" on the command line,
// "start" in Python), so each front end passes it on unchanged.
#pragma once

#include <stdexcept>

namespace wtim::api {

class RequestError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace wtim::api

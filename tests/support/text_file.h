// The whole of a text file as a string, for tests that derive a config or a
// data file from a committed one (empty when it cannot be read: the test's
// own checks on the text then fail, naming what they looked for).
#pragma once

#include <fstream>
#include <sstream>
#include <string>

namespace wtim::test {

inline std::string read_text_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace wtim::test

// ConfigReader's arrays of tables: elements are read by path ("soil[1].id"),
// unknown keys inside them are named with their index, and a key that is not
// an array of tables is an error naming it.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "wtim/config/config_reader.h"

namespace wtim {
namespace {

const char* kTwoPatches = R"(
[terrain]
spacing = 0.1
[[terrain.patch]]
soil = "a.toml"
x_range = [0.0, 1.0]
[[terrain.patch]]
soil = "b.toml"
x_range = [1.0, 2.0]
)";

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigReaderArrays, ElementsAreReadByPathInOrder) {
  const ConfigReader r = ConfigReader::from_string(kTwoPatches, "t.toml");
  ASSERT_EQ(r.array_of_tables_size("terrain.patch"), 2u);
  EXPECT_EQ(ConfigReader::element("terrain.patch", 1), "terrain.patch[1]");
  EXPECT_EQ(r.required_string("terrain.patch[1].soil"), "b.toml");
  EXPECT_EQ(r.optional_numbers<2>("terrain.patch[0].x_range")->at(1), 1.0);
  EXPECT_EQ(r.table_keys("terrain.patch[0]"), (std::vector<std::string>{"soil", "x_range"}));
  EXPECT_EQ(r.array_of_tables_size("terrain.nothing"), 0u);
}

TEST(ConfigReaderArrays, AnUnreadKeyInAnElementIsNamedWithItsIndex) {
  const ConfigReader r = ConfigReader::from_string(kTwoPatches, "t.toml");
  r.number("terrain.spacing");
  for (std::size_t i = 0; i < r.array_of_tables_size("terrain.patch"); ++i) {
    r.required_string(ConfigReader::element("terrain.patch", i) + ".soil");
  }
  r.optional_numbers<2>("terrain.patch[0].x_range");
  EXPECT_EQ(error_of([&] { r.reject_unknown(); }),
            "t.toml: key 'terrain.patch[1].x_range' is not a known setting (misspelt, or in the wrong table?)");
  r.optional_numbers<2>("terrain.patch[1].x_range");
  EXPECT_EQ(error_of([&] { r.reject_unknown(); }), "");
}

TEST(ConfigReaderArrays, ErrorsNameTheKeyAndValue) {
  const ConfigReader r = ConfigReader::from_string("patch = [1, 2]\nn = 2.5\nempty = \"\"\n", "t.toml");
  EXPECT_EQ(error_of([&] { r.array_of_tables_size("patch"); }),
            "t.toml: key 'patch' must be an array of tables ([[patch]]), got [ 1, 2 ]");
  EXPECT_EQ(error_of([&] { r.optional_integer("n"); }), "t.toml: key 'n' must be a whole number, got 2.5");
  EXPECT_EQ(error_of([&] { r.required_string("empty"); }), "t.toml: key 'empty' must not be empty");
  EXPECT_EQ(error_of([&] { r.fail("n", "= 2.5 must be < 2"); }), "t.toml: key 'n' = 2.5 must be < 2");
}

}  // namespace
}  // namespace wtim

find_package(nlohmann_json 3 REQUIRED)
wtim_add_gtest(NAME wtim_plant_tool_test
  SOURCES wtim_plant_tool_test.cpp
  LIBS wtim::plant wtim::lcmtypes nlohmann_json::nlohmann_json
  LABELS unit tools)
target_compile_definitions(wtim_plant_tool_test PRIVATE WTIM_PLANT_BIN="$<TARGET_FILE:wtim-plant>")
add_dependencies(wtim_plant_tool_test wtim-plant)
set_property(DIRECTORY APPEND PROPERTY LABELS tools)
# See tools/wtim-plant/CMakeLists.txt: LCM's double coding needs this at -O3.
target_compile_options(wtim_plant_tool_test PRIVATE -fno-strict-aliasing)

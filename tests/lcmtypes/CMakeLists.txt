if(NOT TARGET wtim::lcmtypes)
  message(STATUS "tests/lcmtypes: wtim::lcmtypes not built (no LCM); skipping its tests")
  return()
endif()
wtim_add_gtest(NAME lcmtypes_test
  SOURCES lcmtypes_test.cpp lcm_log_reader_test.cpp
  LIBS wtim::lcmtypes wtim::drivers wtim::firmware wtim::io
  LABELS unit)
target_compile_definitions(lcmtypes_test PRIVATE WTIM_LCM_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../lcmtypes"
                                            WTIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Java and C++ agree (what lcm-spy relies on).  Only where the jar is built.
if(WTIM_LCMTYPES_JAR)
  wtim_add_gtest(NAME lcmtypes_java_test
    SOURCES java_fingerprint_test.cpp
    LIBS wtim::lcmtypes
    LABELS unit)
  target_compile_definitions(lcmtypes_java_test PRIVATE
    WTIM_LCMTYPES_JAR="${WTIM_LCMTYPES_JAR}" WTIM_LCM_JAR="${LCM_JAR}"
    WTIM_JAVAC="${Java_JAVAC_EXECUTABLE}" WTIM_JAVA="${Java_JAVA_EXECUTABLE}")
  add_dependencies(lcmtypes_java_test wtim_lcmtypes_jar)
endif()

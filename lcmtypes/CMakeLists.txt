# wtim::lcmtypes: the LCM message types of package `wtim`, generated from the
# .lcm files at build time into the build tree (C++ headers, and a Java jar
# for lcm-spy when a JDK and lcm.jar are present).  Without LCM the folder is
# skipped with a message: nothing else in the build needs it.
find_package(LCM)
if(NOT LCM_FOUND OR NOT LCM_GEN_EXECUTABLE)
  set(WTIM_LCMTYPES_JAR "" CACHE INTERNAL "lcm-spy jar, empty when not built")
  message(STATUS "lcmtypes: LCM or lcm-gen not found (Debian: liblcm-dev liblcm-bin); skipping wtim::lcmtypes")
  return()
endif()

# One struct per file, the file named after the struct: the generated header
# name follows from the file name.
file(GLOB WTIM_LCM_FILES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.lcm")
list(SORT WTIM_LCM_FILES)
# Earlier versions of changed messages, renamed (health_v1_t): they keep old
# logs decodable.  Generated like the others; never published.
file(GLOB WTIM_LCM_LEGACY_FILES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/legacy/*.lcm")
list(SORT WTIM_LCM_LEGACY_FILES)
set(WTIM_LCM_FILES "${WTIM_LCM_FILES}" CACHE INTERNAL "The .lcm files of package wtim")
set(_cpp_dir "${CMAKE_CURRENT_BINARY_DIR}/cpp")
set(_headers "")
foreach(lcm_file ${WTIM_LCM_FILES} ${WTIM_LCM_LEGACY_FILES})
  get_filename_component(type_name ${lcm_file} NAME_WE)
  list(APPEND _headers "${_cpp_dir}/wtim/${type_name}.hpp")
endforeach()

add_custom_command(
  OUTPUT ${_headers}
  COMMAND ${CMAKE_COMMAND} -E make_directory "${_cpp_dir}"
  COMMAND ${LCM_GEN_EXECUTABLE} --cpp --cpp-hpath "${_cpp_dir}" ${WTIM_LCM_FILES} ${WTIM_LCM_LEGACY_FILES}
  DEPENDS ${WTIM_LCM_FILES} ${WTIM_LCM_LEGACY_FILES}
  COMMENT "lcm-gen --cpp: wtim message types"
  VERBATIM)
# The parameter ids of soil_estimate_t, generated from the one parameter
# table (firmware_lib params.h): no .lcm file keeps a copy.
add_executable(wtim_gen_param_ids param_ids/gen_param_ids.cpp)
target_link_libraries(wtim_gen_param_ids PRIVATE wtim::firmware wtim_warnings)
set(_param_ids_hpp "${_cpp_dir}/wtim/param_ids.hpp")
set(_param_ids_json "${CMAKE_CURRENT_BINARY_DIR}/param_ids.json")
add_custom_command(
  OUTPUT "${_param_ids_hpp}" "${_param_ids_json}"
  COMMAND ${CMAKE_COMMAND} -E make_directory "${_cpp_dir}/wtim"
  COMMAND wtim_gen_param_ids "${_param_ids_hpp}" "${_param_ids_json}"
  DEPENDS wtim_gen_param_ids
  COMMENT "gen_param_ids: LCM parameter ids from the parameter table"
  VERBATIM)
list(APPEND _headers "${_param_ids_hpp}")
add_custom_target(wtim_lcmtypes_cpp DEPENDS ${_headers} "${_param_ids_json}")

add_library(wtim_lcmtypes INTERFACE)
add_library(wtim::lcmtypes ALIAS wtim_lcmtypes)
set_target_properties(wtim_lcmtypes PROPERTIES EXPORT_NAME lcmtypes)
add_dependencies(wtim_lcmtypes wtim_lcmtypes_cpp)
target_include_directories(wtim_lcmtypes INTERFACE
  $<BUILD_INTERFACE:${_cpp_dir}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(wtim_lcmtypes INTERFACE lcm::lcm)
target_compile_features(wtim_lcmtypes INTERFACE cxx_std_17)
# lcm-gen's C++ (lcm_coretypes.h) moves doubles through int64_t pointers: with
# GCC's strict aliasing at -O2/-O3 a decoded double can read as 0.  Every
# translation unit that includes the generated types gets the flag.
target_compile_options(wtim_lcmtypes INTERFACE $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-fno-strict-aliasing>)

set_property(GLOBAL APPEND PROPERTY WTIM_EXPORTED_TARGETS wtim_lcmtypes)
set_property(GLOBAL APPEND PROPERTY WTIM_PACKAGE_DEPENDENCIES LCM)
install(FILES ${_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/wtim)
install(FILES ${WTIM_LCM_FILES} "${_param_ids_json}" DESTINATION ${CMAKE_INSTALL_DATADIR}/wtim/lcmtypes)
install(FILES ${WTIM_LCM_LEGACY_FILES} DESTINATION ${CMAKE_INSTALL_DATADIR}/wtim/lcmtypes/legacy)

# Java classes for lcm-spy.  Built by default when possible; CI has a JDK.
set(WTIM_LCMTYPES_JAR "" CACHE INTERNAL "lcm-spy jar, empty when not built")
find_package(Java COMPONENTS Runtime Development QUIET)
if(NOT Java_JAVAC_EXECUTABLE OR NOT Java_JAR_EXECUTABLE OR NOT Java_JAVA_EXECUTABLE OR NOT LCM_JAR)
  message(STATUS "lcmtypes: no JDK (javac, jar) or no lcm.jar (Debian: default-jdk-headless liblcm-java); "
                 "skipping the lcm-spy jar")
  return()
endif()
set(_java_dir "${CMAKE_CURRENT_BINARY_DIR}/java")
set(_class_dir "${CMAKE_CURRENT_BINARY_DIR}/classes")
set(WTIM_LCMTYPES_JAR "${CMAKE_CURRENT_BINARY_DIR}/wtim_lcmtypes.jar" CACHE INTERNAL "lcm-spy jar")
add_custom_command(
  OUTPUT "${WTIM_LCMTYPES_JAR}"
  COMMAND ${CMAKE_COMMAND} -E rm -rf "${_java_dir}" "${_class_dir}"
  COMMAND ${CMAKE_COMMAND} -E make_directory "${_java_dir}" "${_class_dir}"
  COMMAND ${LCM_GEN_EXECUTABLE} --java --jpath "${_java_dir}" ${WTIM_LCM_FILES} ${WTIM_LCM_LEGACY_FILES}
  COMMAND ${CMAKE_COMMAND} -D "JAVA_DIR=${_java_dir}" -D "CLASS_DIR=${_class_dir}" -D "LCM_JAR=${LCM_JAR}"
          -D "JAVAC=${Java_JAVAC_EXECUTABLE}" -P "${CMAKE_CURRENT_SOURCE_DIR}/compile_java.cmake"
  COMMAND ${Java_JAR_EXECUTABLE} cf "${WTIM_LCMTYPES_JAR}" -C "${_class_dir}" .
  DEPENDS ${WTIM_LCM_FILES} ${WTIM_LCM_LEGACY_FILES} "${CMAKE_CURRENT_SOURCE_DIR}/compile_java.cmake"
  COMMENT "lcm-gen --java and javac: wtim_lcmtypes.jar for lcm-spy"
  VERBATIM)
add_custom_target(wtim_lcmtypes_jar ALL DEPENDS "${WTIM_LCMTYPES_JAR}")
install(FILES "${WTIM_LCMTYPES_JAR}" DESTINATION ${CMAKE_INSTALL_DATADIR}/java)

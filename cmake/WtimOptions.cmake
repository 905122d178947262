# Build options and the project-wide warning flags.
option(WTIM_BUILD_HOST "Build the host libraries and tools (config, CLI, estimator, drivers)" ON)
option(WTIM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(WTIM_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(WTIM_WERROR "Treat warnings as errors" OFF)
option(WTIM_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(WTIM_FUZZ "Build the libFuzzer targets (clang++ only), in a tree of their own" OFF)

add_library(wtim_warnings INTERFACE)
target_compile_options(wtim_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion-null
                                               $<$<BOOL:${WTIM_WERROR}>:-Werror>)
if(WTIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
# The fuzzing tree instruments every library for coverage (so that libFuzzer
# sees inside the parsers) and runs it under ASan + UBSan; an undefined
# behaviour aborts, so the fuzzer keeps its input.
if(WTIM_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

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
# Eigen takes glibc's malloc for 16-byte aligned except under
# __SANITIZE_ADDRESS__, and then allocates with its own offset scheme
# (handmade_aligned_malloc).  Debian's libceres.a is built without ASan and
# frees Eigen storage with plain free(): when the linker picks our instance of
# an Eigen template for Ceres' calls, Ceres frees a pointer 16 bytes into our
# block (ASan: bad-free in CovarianceImpl, seen once the estimator grew).
# ASan's malloc aligns to 16 bytes as glibc's does, so the assumption holds.
set(WTIM_EIGEN_MATCH_CERES EIGEN_MALLOC_ALREADY_ALIGNED=1)
if(WTIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_compile_definitions(${WTIM_EIGEN_MATCH_CERES})
  add_link_options(-fsanitize=address,undefined)
endif()
# The fuzzing tree instruments every library for coverage (so that libFuzzer
# sees inside the parsers) and runs it under ASan + UBSan; an undefined
# behaviour aborts, so the fuzzer keeps its input.
if(WTIM_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_compile_definitions(${WTIM_EIGEN_MATCH_CERES})
  add_link_options(-fsanitize=address,undefined)
endif()

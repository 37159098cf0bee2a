# Warnings and sanitizers as an interface target, so they apply to our code
# only (third-party headers come in as SYSTEM includes and stay quiet).
add_library(formation_compiler_options INTERFACE)
add_library(formation::compiler_options ALIAS formation_compiler_options)

target_compile_options(formation_compiler_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Woverloaded-virtual
  -Wnull-dereference -Wformat=2 -Wimplicit-fallthrough)
if(FORMATION_WERROR)
  target_compile_options(formation_compiler_options INTERFACE -Werror)
endif()

if(FORMATION_SANITIZE)
  set(_formation_sanitizers -fsanitize=address,undefined -fno-omit-frame-pointer
                            -fno-sanitize-recover=undefined)
  target_compile_options(formation_compiler_options INTERFACE ${_formation_sanitizers})
  target_link_options(formation_compiler_options INTERFACE ${_formation_sanitizers})
endif()

# libFuzzer: our code carries the fuzzer's coverage instrumentation (the
# fuzz targets themselves link -fsanitize=fuzzer, tests/fuzz/).
if(FORMATION_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FORMATION_BUILD_FUZZERS needs clang (CXX=clang++)")
  endif()
  target_compile_options(formation_compiler_options INTERFACE -fsanitize=fuzzer-no-link)
endif()

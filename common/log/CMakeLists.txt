# The programs' log (spdlog, Debian's libspdlog-dev): formation/log/log.h.
find_package(spdlog REQUIRED)
add_library(formation_log STATIC src/log.cpp src/progress.cpp)
add_library(formation::log ALIAS formation_log)
target_include_directories(formation_log PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(formation_log PUBLIC spdlog::spdlog CLI11::CLI11 PRIVATE formation::compiler_options)
target_compile_definitions(formation_log PRIVATE FORMATION_VERSION="${PROJECT_VERSION}")

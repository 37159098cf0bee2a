# ground_station: threats, lockstep clock, logs and results (docs/distributed.md).
# The operator protocol is a library so that its parser is unit-tested.
add_library(formation_operator_commands STATIC operator_commands.cpp)
target_include_directories(formation_operator_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(formation_operator_commands PUBLIC formation::model PRIVATE formation::compiler_options)
add_executable(ground_station ground_station.cpp)
target_link_libraries(ground_station PRIVATE
  formation::dds formation_operator_commands formation::model formation::report CLI11::CLI11 formation::compiler_options)

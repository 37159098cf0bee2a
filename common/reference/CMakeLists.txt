# The centralized reference simulator (no DDS): formation_reference.
add_library(formation_reference_mission STATIC reference_mission.cpp)
target_include_directories(formation_reference_mission PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(formation_reference_mission
  PUBLIC formation::model formation::planning formation::solver
  PRIVATE formation::compiler_options)

add_executable(formation_reference formation_reference_main.cpp)
target_link_libraries(formation_reference PRIVATE
  formation_reference_mission formation::report CLI11::CLI11 formation::log formation::compiler_options)

# Scenarios of any size (benchmarks, scaling runs).
add_executable(formation_scenario formation_scenario_main.cpp)
target_link_libraries(formation_scenario PRIVATE formation::model CLI11::CLI11 formation::log formation::compiler_options)

# Two runs of one scenario side by side, recomputed from trajectory.csv.
add_executable(formation_compare formation_compare_main.cpp)
target_link_libraries(formation_compare PRIVATE formation::model CLI11::CLI11 formation::log formation::compiler_options)

# The exchange rounds, open loop, against the joint solve (docs/distributed.md).
add_executable(formation_rounds formation_rounds_main.cpp)
target_link_libraries(formation_rounds PRIVATE formation::planning formation::model CLI11::CLI11 formation::log formation::compiler_options)

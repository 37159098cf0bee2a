# The centralized reference mission (no DDS) and the in-process swarm's
# driver shared by formation_reference and the tests.
add_library(formation_reference_mission STATIC reference_mission.cpp)
target_include_directories(formation_reference_mission PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(formation_reference_mission
  PUBLIC formation::model formation::planning formation::solver
  PRIVATE formation::compiler_options)

# The mission's services around the method (docs/faults.md): who holds which
# slot and target (assignment), the faults and operator commands in force
# (fault state, the event log), and the simulated radio both transports
# apply. No solver, no transport.
add_library(formation_mission STATIC
  src/assignment.cpp
  src/fault_state.cpp
  src/radio.cpp)
add_library(formation::mission ALIAS formation_mission)
target_include_directories(formation_mission
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(formation_mission
  PUBLIC formation::model
  PRIVATE formation::compiler_options)

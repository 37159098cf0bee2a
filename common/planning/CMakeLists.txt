# The distributed method without a transport (docs/distributed.md): the
# messages a planner exchanges, the pair split of the couplings, one UAV's
# local planner and the step protocol that drives it.
add_library(formation_planning STATIC
  src/coupling.cpp
  src/local_planner.cpp
  src/messages.cpp
  src/round_problem.cpp
  src/round_residual.cpp
  src/shield_coupling.cpp
  src/solve_outcome.cpp
  src/state_scope.cpp
  src/step_runner.cpp
  src/telemetry.cpp)
add_library(formation::planning ALIAS formation_planning)
target_include_directories(formation_planning
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(formation_planning
  PUBLIC formation::model formation::mission formation::solver formation::log
  PRIVATE formation::compiler_options)

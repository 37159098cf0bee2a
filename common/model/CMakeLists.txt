# The formation model of the seed paper's §3 (docs/model.md): scenario
# files, kinematics, threat geometry, the NLP builders, metrics.
add_library(formation_model
  src/communication_graph.cpp
  src/flight_record.cpp
  src/formation_problem.cpp
  src/formation_constraints.cpp
  src/metrics.cpp
  src/problem_builder.cpp
  src/reach.cpp
  src/limits.cpp
  src/wire_bounds.cpp
  src/output_dir.cpp
  src/safety.cpp
  src/stage_cost.cpp
  src/scenario.cpp
  src/scenario_file.cpp
  src/scenario_generator.cpp
  src/scenario_overrides.cpp
  src/scenario_timeline.cpp
  src/step_figures.cpp
  src/threat_geometry.cpp)
add_library(formation::model ALIAS formation_model)
target_include_directories(formation_model
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(formation_model
  PUBLIC formation::solver Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp formation::compiler_options)

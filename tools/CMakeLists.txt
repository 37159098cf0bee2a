# The single-process programs beside the agent and the ground station: the
# centralized reference and the in-process swarm, the scenario generator,
# the comparison of two runs, the open-loop round study and the report.

# The centralized reference, the naive baseline, the ablations and the
# in-process swarm (--policy distributed): formation_reference.
add_executable(formation_reference formation_reference.cpp)
target_link_libraries(formation_reference PRIVATE
  formation_reference_mission formation::sim formation::report CLI11::CLI11 formation::log formation::compiler_options)

# Scenarios of any size (benchmarks, scaling runs).
add_executable(formation_scenario formation_scenario.cpp)
target_link_libraries(formation_scenario PRIVATE formation::model CLI11::CLI11 formation::log formation::compiler_options)

# Two runs of one scenario side by side, recomputed from trajectory.csv.
add_executable(formation_compare formation_compare.cpp)
target_link_libraries(formation_compare PRIVATE formation::model CLI11::CLI11 formation::log formation::compiler_options)

# The exchange rounds, open loop, against the joint solve (docs/distributed.md).
add_executable(formation_rounds formation_rounds.cpp)
target_link_libraries(formation_rounds PRIVATE formation::sim formation::model CLI11::CLI11 formation::log
                      formation::compiler_options)

# report.html again from a run's output directory (docs/report.md).
add_executable(formation_report_tool formation_report.cpp)
set_target_properties(formation_report_tool PROPERTIES OUTPUT_NAME formation_report)
target_link_libraries(formation_report_tool PRIVATE formation::report CLI11::CLI11 formation::log formation::compiler_options)

# A mission recorded live from DDS (docs/recording.md): JSON lines that
# tools/mcap/record-mcap.cjs makes into an MCAP recording.
add_executable(formation_record formation_record.cpp)
target_link_libraries(formation_record PRIVATE formation::dds formation::model CLI11::CLI11 formation::log
                      formation::compiler_options)

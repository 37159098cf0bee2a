# common/: libraries shared by the agents, the ground station and the tools.
#   log/        every program's log (spdlog), --log-level
#   solver/     the primal-dual interior-point NLP solver (no DDS dependency)
#   model/      the formation model: scenarios, constraints, costs, metrics
#   planning/   the distributed method without a transport: local planner, in-process swarm
#   reference/  formation_reference, the centralized single-process run
#   dds/        message types (generated from idl/) and the DDS participant wrapper
#   report/     report.html from a run's output directory (formation_report)
add_subdirectory(log)
add_subdirectory(solver)
add_subdirectory(model)
add_subdirectory(planning)
add_subdirectory(reference)
add_subdirectory(dds)
add_subdirectory(report)

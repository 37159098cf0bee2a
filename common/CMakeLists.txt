# common/: libraries shared by the agents, the ground station and tools/ (programs live there).
#   log/        every program's log (spdlog), --log-level
#   solver/     the primal-dual interior-point NLP solver (no DDS dependency)
#   model/      the formation model: scenarios, constraints, costs, metrics
#   mission/    assignment of slots and targets, faults and the event log, the simulated radio
#   planning/   the distributed method without a transport: local planner, step protocol
#   sim/        the in-process swarm over an in-memory network, the open-loop round study
#   reference/  the centralized reference mission
#   dds/        message types (generated from idl/) and the DDS participant wrapper
#   report/     report.html from a run's output directory
add_subdirectory(log)
add_subdirectory(solver)
add_subdirectory(model)
add_subdirectory(mission)
add_subdirectory(planning)
add_subdirectory(sim)
add_subdirectory(reference)
add_subdirectory(dds)
add_subdirectory(report)

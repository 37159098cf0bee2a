# common/: libraries shared by the agents, the ground station and the tools.
#   solver/  the primal-dual interior-point NLP solver (no DDS dependency)
add_subdirectory(solver)

# The in-process simulation of the distributed method (no DDS): N planners
# and their step runners over an in-memory network (the swarm), and the
# open-loop study of the exchange rounds against the joint solve.
add_library(formation_sim STATIC
  src/memory_exchange.cpp
  src/round_study.cpp
  src/swarm.cpp)
add_library(formation::sim ALIAS formation_sim)
target_include_directories(formation_sim
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
find_package(Threads REQUIRED)
target_link_libraries(formation_sim
  PUBLIC formation::planning formation::model Threads::Threads
  PRIVATE formation::compiler_options)

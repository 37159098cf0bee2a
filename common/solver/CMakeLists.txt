# The primal-dual interior-point NLP solver (seed paper §4.2). No DDS here.
add_library(formation_solver
  src/derivative_checker.cpp
  src/initialization.cpp
  src/interior_point_solver.cpp
  src/kkt_system.cpp
  src/ldl_factorization.cpp
  src/line_search.cpp
  src/line_search_filter.cpp
  src/line_search_l1.cpp
  src/line_search_paper.cpp
  src/newton_step.cpp
  src/problem_data.cpp
  src/result.cpp
  src/settings.cpp
  src/termination.cpp)
add_library(formation::solver ALIAS formation_solver)
target_include_directories(formation_solver
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE src)
# SuiteSparse stays private: no SuiteSparse type appears in a public header.
target_link_libraries(formation_solver
  PUBLIC Eigen3::Eigen
  PRIVATE SuiteSparse::LDL formation::compiler_options)

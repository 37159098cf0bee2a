# Benchmarks: our solver side by side with Ipopt (coinor-libipopt-dev, MUMPS).
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_library(formation_ipopt_adapter STATIC ipopt_adapter.cpp)
target_link_libraries(formation_ipopt_adapter
  PUBLIC formation::solver
  PRIVATE PkgConfig::IPOPT formation::compiler_options)

add_executable(solver_benchmark solver_benchmark.cpp)
target_link_libraries(solver_benchmark PRIVATE
  formation_ipopt_adapter formation_test_problems formation::model CLI11::CLI11
  nlohmann_json::nlohmann_json formation::compiler_options)

# Smoke test only: the benchmark runs and both solvers agree. Never a timing assertion.
if(FORMATION_BUILD_TESTS)
  add_test(NAME solver_benchmark_smoke COMMAND solver_benchmark --repetitions 3 --filter HS07)
  set_tests_properties(solver_benchmark_smoke PROPERTIES LABELS "benchmark-smoke" ${COMPUTES})
endif()

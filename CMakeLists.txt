cmake_minimum_required(VERSION 3.22)
project(uav_formation VERSION 0.1.0
        DESCRIPTION "Distributed UAV formation reconfiguration with a primal-dual interior-point solver over Fast DDS"
        LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(FORMATION_BUILD_TESTS "Build the GoogleTest suites" ON)
option(FORMATION_BUILD_BENCHMARKS "Build the benchmarks (need Ipopt)" ON)
option(FORMATION_WERROR "Treat warnings in our code as errors" OFF)
option(FORMATION_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FORMATION_BUILD_FUZZERS "Build the libFuzzer targets (clang; deploy/fuzz.sh)" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/common/cmake)
include(FormationCompilerOptions)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SuiteSparseLDL REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)

add_subdirectory(common)
add_subdirectory(agent)
add_subdirectory(ground_station)
add_subdirectory(tools)

# cmake --install: the programs, the launcher, the QoS profiles and the
# scenarios under one prefix; an installed program finds the profiles in
# <prefix>/share/uav_formation/dds (common/dds/qos_file.h), never in the source tree.
include(GNUInstallDirs)
install(TARGETS uav_agent ground_station formation_reference formation_report_tool formation_scenario
                formation_compare formation_rounds formation_record
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(PROGRAMS deploy/run-local.sh DESTINATION ${CMAKE_INSTALL_BINDIR} RENAME formation-run-local)
install(PROGRAMS deploy/shm-clean.sh DESTINATION ${CMAKE_INSTALL_BINDIR} RENAME formation-shm-clean)
install(PROGRAMS deploy/dds/random-domain.sh DESTINATION ${CMAKE_INSTALL_BINDIR} RENAME formation-random-domain)
install(PROGRAMS deploy/run-host.sh DESTINATION ${CMAKE_INSTALL_BINDIR} RENAME formation-run-host)
install(PROGRAMS deploy/keystore.sh DESTINATION ${CMAKE_INSTALL_BINDIR} RENAME formation-keystore)
install(FILES deploy/dds/formation_qos.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/uav_formation/dds)
install(DIRECTORY deploy/scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/uav_formation/scenarios
        FILES_MATCHING PATTERN "*.yaml")
# systemd units (docs/deployment.md), with the install prefix's bin/ in
# ExecStart: written at install time, so that --prefix is the one used.
# The example environment file names the installed scenarios the same way.
foreach(unit formation-discovery.service ground-station.service uav-agent@.service uav-agent-rejoin@.service
             formation.env.example)
  install(CODE "
    set(BINDIR \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}\")
    set(SCENARIODIR \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/uav_formation/scenarios\")
    configure_file(\"${PROJECT_SOURCE_DIR}/deploy/systemd/${unit}.in\"
                   \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/uav_formation/systemd/${unit}\" @ONLY)
    message(STATUS \"Installing: \${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/uav_formation/systemd/${unit}\")")
endforeach()

if(FORMATION_BUILD_TESTS OR FORMATION_BUILD_BENCHMARKS)
  enable_testing()
  add_subdirectory(tests)
endif()

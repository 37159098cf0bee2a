# DDS layer: the message types generated from idl/ by fastddsgen at build
# time (never committed) and a small participant wrapper.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(OpenSSL REQUIRED)  # checks the DDS Security files before Fast DDS reads them
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(_idl ${PROJECT_SOURCE_DIR}/idl/formation.idl)
set(_gen ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(_gen_files ${_gen}/formation.cxx ${_gen}/formation.h
               ${_gen}/formationPubSubTypes.cxx ${_gen}/formationPubSubTypes.h)
add_custom_command(
  OUTPUT ${_gen_files}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_gen}
  COMMAND ${FASTDDSGEN} -replace -d ${_gen} ${_idl}
  DEPENDS ${_idl}
  COMMENT "fastddsgen idl/formation.idl"
  VERBATIM)

add_library(formation_dds STATIC src/node.cpp src/domain_ports.cpp src/conversions.cpp src/qos_file.cpp src/security.cpp src/command_line.cpp src/naming.cpp src/sample_json.cpp src/writer_owners.cpp ${_gen}/formation.cxx ${_gen}/formationPubSubTypes.cxx)
add_library(formation::dds ALIAS formation_dds)
target_include_directories(formation_dds PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${_gen}>)
target_link_libraries(formation_dds PUBLIC formation::model formation::planning fastrtps fastcdr nlohmann_json::nlohmann_json PRIVATE OpenSSL::Crypto formation::log formation::compiler_options)
# The generated code is not ours: no extra warnings on it.
set_source_files_properties(${_gen}/formation.cxx ${_gen}/formationPubSubTypes.cxx
  PROPERTIES COMPILE_OPTIONS "-w")
# The QoS profiles where an installed program finds them (qos_file.h): the
# build tree gets the same layout, build/share/uav_formation/dds/.
configure_file(${PROJECT_SOURCE_DIR}/deploy/dds/formation_qos.xml
               ${PROJECT_BINARY_DIR}/share/uav_formation/dds/formation_qos.xml COPYONLY)

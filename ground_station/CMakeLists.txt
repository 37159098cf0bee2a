# ground_station: threats, lockstep clock, logs and results (docs/distributed.md).
add_executable(ground_station ground_station.cpp)
target_link_libraries(ground_station PRIVATE
  formation::dds formation::model CLI11::CLI11 formation::compiler_options)

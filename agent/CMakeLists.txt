# uav_agent: one UAV per process (docs/distributed.md).
add_executable(uav_agent main.cpp uav_agent.cpp dds_exchange.cpp shared_inbox.cpp)
target_link_libraries(uav_agent PRIVATE
  formation::dds formation::planning formation::model CLI11::CLI11 formation::log formation::compiler_options)

# Transport latency (issue 13): ping-pong of a PoseStamped and a 320x240
# image, in process, over DDS within a process, between two processes and
# (bench/fleet_netns_latency.sh) between two network namespaces.
# build/bench/fleet_transport
if(TARGET aploop::fleet)
  add_executable(fleet_transport ${CMAKE_CURRENT_LIST_DIR}/fleet_transport.cpp)
  target_link_libraries(fleet_transport PRIVATE aploop::fleet CLI11::CLI11 aploop_warnings)
endif()

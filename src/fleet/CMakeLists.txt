# The fleet (issue 13): a transport for the robot graph over Cyclone DDS with
# ROS 2 wire-compatible names and types, map sharing and merging between
# robots, MCAP recordings. Cyclone DDS's headers stay in the dds_*.cpp files.

# Names: ROS 2 topic names and their DDS topics.
set(FLEET_NAME_SOURCES topic_names.cpp)
set(FLEET_NAME_TESTS topic_names_test.cpp)

# Transport over DDS: ROS 2 message types (our IDL), QoS, discovery.
set(FLEET_TRANSPORT_SOURCES)
set(FLEET_TRANSPORT_TESTS)

# Maps: keyframes, place recognition, Sim(3) verification, pose graph, merge.
set(FLEET_MAP_SOURCES)
set(FLEET_MAP_TESTS)

# Recordings: CDR encoding of the ROS 2 messages, MCAP writer and reader. A
# library of its own (core only, no middleware, no robot), so the recorder and
# its fuzzers build without the rest of the fleet.
aploop_module(fleet_record
  SOURCES cdr.cpp ros2_cdr.cpp ros2_schemas.cpp ros2_convert.cpp mcap_format.cpp mcap_writer.cpp
          mcap_reader.cpp ros2_bag.cpp
  TESTS mcap_test.cpp cdr_test.cpp
  DEPS aploop::core Eigen3::Eigen
  PRIVATE_DEPS ZLIB::ZLIB PkgConfig::ZSTD)

aploop_module(fleet
  SOURCES ${FLEET_NAME_SOURCES} ${FLEET_TRANSPORT_SOURCES} ${FLEET_MAP_SOURCES}
  TESTS ${FLEET_NAME_TESTS} ${FLEET_TRANSPORT_TESTS} ${FLEET_MAP_TESTS}
  DEPS aploop::core aploop::fleet_record aploop::robot Eigen3::Eigen Threads::Threads
  PRIVATE_DEPS)

# The fleet (issue 13): a transport for the robot graph over Cyclone DDS with
# ROS 2 wire-compatible names and types, map sharing and merging between
# robots, MCAP recordings. Cyclone DDS's headers stay in the dds_*.cpp files.

# Names: ROS 2 topic names and their DDS topics.
set(FLEET_NAME_SOURCES topic_names.cpp)
set(FLEET_NAME_TESTS topic_names_test.cpp)

# Transport over DDS: ROS 2 message types (our IDL), QoS, discovery.
set(FLEET_TRANSPORT_SOURCES qos.cpp transport.cpp in_process_transport.cpp dds_transport.cpp
    dds_codec.cpp message_yaml.cpp robot_nodes.cpp)
set(FLEET_TRANSPORT_TESTS transport_test.cpp transport_peer_test.cpp messages_test.cpp
    cdr_layout_test.cpp topic_bridge_test.cpp message_yaml_test.cpp)
set(FLEET_TRANSPORT_IDL builtin_interfaces std_msgs geometry_msgs sensor_msgs nav_msgs tf2_msgs
    aploop_msgs)

# Maps: keyframes, place recognition, Sim(3) verification, pose graph, merge.
set(FLEET_MAP_SOURCES keyframe.cpp sim3.cpp place_recognition.cpp sim3_ransac.cpp pose_graph.cpp
    merger.cpp synthetic_keyframes.cpp synthetic_fleet.cpp keyframe_producer.cpp keyframe_msg.cpp
    merge_node.cpp)
set(FLEET_MAP_TESTS sim3_ransac_test.cpp place_recognition_test.cpp pose_graph_test.cpp
    merger_test.cpp keyframe_producer_test.cpp keyframe_msg_test.cpp merge_node_test.cpp)

# Recordings: CDR encoding of the ROS 2 messages, MCAP writer and reader. A
# library of its own (core only, no middleware, no robot), so the recorder and
# its fuzzers build without the rest of the fleet.
aploop_module(fleet_record
  SOURCES cdr.cpp ros2_cdr.cpp ros2_schemas.cpp ros2_convert.cpp mcap_format.cpp mcap_writer.cpp
          mcap_reader.cpp ros2_bag.cpp message_checks.cpp
  TESTS mcap_test.cpp cdr_test.cpp message_checks_test.cpp
  DEPS aploop::core Eigen3::Eigen
  PRIVATE_DEPS ZLIB::ZLIB PkgConfig::ZSTD)

aploop_module(fleet
  SOURCES ${FLEET_NAME_SOURCES} ${FLEET_TRANSPORT_SOURCES} ${FLEET_MAP_SOURCES}
  TESTS ${FLEET_NAME_TESTS} ${FLEET_TRANSPORT_TESTS} ${FLEET_MAP_TESTS}
  DEPS aploop::core aploop::fleet_record aploop::robot Eigen3::Eigen Threads::Threads
  PRIVATE_DEPS CycloneDDS::ddsc yaml-cpp Ceres::ceres OpenCV::features2d nlohmann_json::nlohmann_json)

# The C types of our IDL (idlc at build time; idlc_generate comes with
# find_package(CycloneDDS)), compiled into aploop_fleet itself rather than
# linked as a separate target, so the exported package carries no extra
# library. Final extensibility: ROS 2 types are final and XCDR1-encoded.
# Every file depends on all IDL files, since they include each other. The
# generated C is not ours to warn about.
enable_language(C)
list(TRANSFORM FLEET_TRANSPORT_IDL PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/idl/)
list(TRANSFORM FLEET_TRANSPORT_IDL APPEND .idl)
idlc_generate(TARGET aploop_fleet_idl FILES ${FLEET_TRANSPORT_IDL} DEFAULT_EXTENSIBILITY final
              INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/idl DEPENDS ${FLEET_TRANSPORT_IDL})
get_target_property(_fleet_idl_sources aploop_fleet_idl INTERFACE_SOURCES)
target_sources(aploop_fleet PRIVATE ${_fleet_idl_sources})
# idlc's C files stay out of the unity batches: each defines the same static
# helper names for its own types.
set_source_files_properties(${_fleet_idl_sources} PROPERTIES COMPILE_OPTIONS -w
                                                             SKIP_UNITY_BUILD_INCLUSION ON)
target_include_directories(aploop_fleet PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
add_dependencies(aploop_fleet aploop_fleet_idl_generate)

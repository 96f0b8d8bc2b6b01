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
set(FLEET_MAP_SOURCES keyframe.cpp sim3.cpp place_recognition.cpp sim3_ransac.cpp pose_graph.cpp
    merger.cpp synthetic_keyframes.cpp keyframe_producer.cpp)
set(FLEET_MAP_TESTS sim3_ransac_test.cpp place_recognition_test.cpp pose_graph_test.cpp
    merger_test.cpp keyframe_producer_test.cpp)

# Recording: CDR encoding, MCAP writer and reader.
set(FLEET_RECORD_SOURCES)
set(FLEET_RECORD_TESTS)

aploop_module(fleet
  SOURCES ${FLEET_NAME_SOURCES} ${FLEET_TRANSPORT_SOURCES} ${FLEET_MAP_SOURCES}
          ${FLEET_RECORD_SOURCES}
  TESTS ${FLEET_NAME_TESTS} ${FLEET_TRANSPORT_TESTS} ${FLEET_MAP_TESTS} ${FLEET_RECORD_TESTS}
  DEPS aploop::core aploop::robot Eigen3::Eigen Threads::Threads
  PRIVATE_DEPS
  Ceres::ceres
  OpenCV::features2d
  )

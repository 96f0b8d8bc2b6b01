# Closed-loop flights of the simulated FlyPi (issue 12): tracking RMSE/max,
# landing error, estimate error, control step time. build/bench/robot_flight
if(TARGET aploop::robot AND TARGET aploop::sim)
  add_executable(robot_flight ${CMAKE_CURRENT_LIST_DIR}/robot_flight.cpp)
  target_link_libraries(robot_flight PRIVATE aploop::robot aploop::sim aploop::eval CLI11::CLI11
                                             aploop_warnings)
endif()
# How late a bare 400 Hz loop wakes on this machine (the rate loop's floor).
if(TARGET aploop::robot)
  add_executable(robot_wakeup ${CMAKE_CURRENT_LIST_DIR}/robot_wakeup.cpp)
  target_link_libraries(robot_wakeup PRIVATE aploop::robot CLI11::CLI11 aploop_warnings)
endif()

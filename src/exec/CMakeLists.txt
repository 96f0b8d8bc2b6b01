# MuJoCo's headers stay in physics_world.cpp (the one file that includes them).
# The geometry module (cloud-mode perception) is used by observe_cloud.cpp
# only, through its plain Eigen/std headers: PCL stays inside geometry.
aploop_module(exec
  SOURCES arm_kinematics.cpp inverse_kinematics.cpp physics_body.cpp mjcf.cpp physics_world.cpp
          observe.cpp primitives.cpp world_builder.cpp executor.cpp faults.cpp snapshot.cpp
          recovery.cpp observe_cloud.cpp animation.cpp holder_slot.cpp
  TESTS arm_kinematics_test.cpp physics_world_test.cpp observe_test.cpp primitives_test.cpp
        world_builder_test.cpp executor_test.cpp recovery_test.cpp observe_cloud_test.cpp
        animation_test.cpp holder_slot_test.cpp
  DEPS aploop::core aploop::sim aploop::sec Eigen3::Eigen
  PRIVATE_DEPS mujoco::mujoco OpenCV::core OpenCV::videoio aploop::geometry
  TEST_DEPS OpenCV::videoio)

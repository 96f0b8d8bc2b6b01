# A separate project using an installed aploop, as a user would:
#   cmake -S tests/install_consumer -B b -DCMAKE_PREFIX_PATH=<prefix> && cmake --build b
# tests/install_test.sh builds and runs it against a temporary prefix.
cmake_minimum_required(VERSION 3.25)
project(aploop_install_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(aploop 0.1 REQUIRED)

add_executable(plan_scenario2 main.cpp)
target_link_libraries(plan_scenario2 PRIVATE aploop::sec)
# The package says where its data went; the program could also call
# aploop::data_dir() when it is installed into the same prefix.
target_compile_definitions(plan_scenario2 PRIVATE CONSUMER_DATA_DIR="${aploop_DATA_DIR}")

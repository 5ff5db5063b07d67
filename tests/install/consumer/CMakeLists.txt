# A project outside hexmpc's tree that uses the installed library: find_package(hexmpc) and the
# target hexmpc::core, as a ROS node or an offboard program would.
cmake_minimum_required(VERSION 3.20)
project(hexmpc_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(hexmpc 0.1 REQUIRED)
add_executable(hexmpc_consumer main.cpp)
target_link_libraries(hexmpc_consumer PRIVATE hexmpc::core)

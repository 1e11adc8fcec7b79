# An outside project using an installed centrist:
#   cmake --install build --prefix /opt/centrist
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=/opt/centrist
cmake_minimum_required(VERSION 3.20)
project(centrist_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(centrist 0.1 REQUIRED)
add_executable(classify main.cpp)
target_link_libraries(classify PRIVATE centrist::centrist)

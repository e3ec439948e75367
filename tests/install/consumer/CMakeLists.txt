# A project outside the eeh tree that uses an installed eeh through its
# CMake package (tests/install/install_test.sh configures it with
# CMAKE_PREFIX_PATH = the install prefix).
cmake_minimum_required(VERSION 3.18)
project(eeh_consumer LANGUAGES C)
find_package(eeh 0.1 REQUIRED)
add_executable(consumer_shared consumer.c)
target_link_libraries(consumer_shared PRIVATE eeh::eeh m)
add_executable(consumer_static consumer.c)
target_link_libraries(consumer_static PRIVATE eeh::eeh_static m)

# A host project that finds an installed copvk and renders with it.
cmake_minimum_required(VERSION 3.25)
project(copvk_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(copvk REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE copvk::engine)

# A host project that finds an installed copvk: renders with the engine, runs COP on a timeline
# built in memory (examples/cop_in_memory.cpp), and compiles the README's embedding snippet
# (README_SNIPPET, extracted by cmake/test_package.cmake).
cmake_minimum_required(VERSION 3.25)
project(copvk_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(copvk REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE copvk::engine)
add_executable(cop_in_memory ${CMAKE_CURRENT_LIST_DIR}/../../examples/cop_in_memory.cpp)
target_link_libraries(cop_in_memory PRIVATE copvk::cop)
add_library(readme_snippet OBJECT ${README_SNIPPET})
target_link_libraries(readme_snippet PRIVATE copvk::cop)

cmake_minimum_required(VERSION 3.25)
project(copvk VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(COPVK_BUILD_TESTS "Build the Catch2 test suite" ON)
option(COPVK_BUILD_APPS "Build the copvk command-line tool" ON)
option(COPVK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(COPVK_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

option(COPVK_BUILD_FUZZERS "Build the libFuzzer targets of fuzz/ (clang; scripts/fuzz.sh)" OFF)
if(COPVK_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "COPVK_BUILD_FUZZERS needs clang (libFuzzer): CXX=clang++")
  endif()
  # Everything is instrumented for coverage; only the fuzz targets link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined
                      -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

find_package(Vulkan REQUIRED)   # headers only: copvk loads libvulkan at run time
find_package(Threads REQUIRED)
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)

add_subdirectory(shaders)
add_subdirectory(engine)
add_subdirectory(optim)
add_subdirectory(apps/cop)
if(COPVK_BUILD_APPS OR COPVK_BUILD_TESTS)
  add_subdirectory(apps)
endif()
if(COPVK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(COPVK_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/copvkConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/copvkConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/copvk)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/copvkConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/copvkConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/copvkConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/copvk)

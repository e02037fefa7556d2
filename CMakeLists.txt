# incremesh: the compiled core (C++17) and its Python binding.
#
# Every translation unit of the core is compiled with -ffp-contract=off and without
# fast-math: the predicate layer's error bounds assume each floating-point operation is
# rounded once, to nearest, in binary64. Predicates are templates inlined into their
# callers (the triangulations, the mesher), so the flag applies to the whole target.
cmake_minimum_required(VERSION 3.18)
project(incremesh LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(INCREMESH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(INCREMESH_PYTHON "Build the Python extension module" ON)
option(INCREMESH_CPP_TESTS "Build the C++ self-test executable" OFF)

# The core: every .cpp under src_cpp/ except the bindings and the C++ tests.
file(GLOB_RECURSE INCREMESH_CORE_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/src_cpp/core/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src_cpp/predicates/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src_cpp/delaunay/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src_cpp/mesh2d/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src_cpp/mesh3d/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src_cpp/refine/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src_cpp/plc/*.cpp)
add_library(incremesh_core STATIC ${INCREMESH_CORE_SOURCES})
target_include_directories(incremesh_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src_cpp)
# std::thread (the 3D mesher's second thread, Mesh3DOptions::threads).
find_package(Threads REQUIRED)
target_link_libraries(incremesh_core PUBLIC Threads::Threads)

if(MSVC)
  target_compile_options(incremesh_core PUBLIC /fp:precise /W3)
else()
  target_compile_options(incremesh_core PUBLIC -ffp-contract=off -fno-fast-math -Wall -Wextra)
  if(CMAKE_BUILD_TYPE STREQUAL "Release")
    target_compile_options(incremesh_core PUBLIC -O3)
  endif()
  # The core is linked statically into the module (and the C++ tests): nothing outside needs
  # its symbols, so calls between its translation units need no PLT and the compiler may
  # inline its own functions (-fPIC alone assumes any of them could be interposed).
  target_compile_options(incremesh_core PRIVATE -fvisibility=hidden -fvisibility-inlines-hidden
                         -fno-semantic-interposition)
endif()

if(INCREMESH_SANITIZE)
  target_compile_options(incremesh_core PUBLIC -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(incremesh_core PUBLIC -fsanitize=address,undefined)
endif()

if(INCREMESH_PYTHON)
  find_package(Python COMPONENTS Interpreter Development.Module REQUIRED)
  find_package(pybind11 CONFIG REQUIRED)
  file(GLOB_RECURSE INCREMESH_BINDING_SOURCES CONFIGURE_DEPENDS
       ${CMAKE_CURRENT_SOURCE_DIR}/src_cpp/bindings/*.cpp)
  pybind11_add_module(_core ${INCREMESH_BINDING_SOURCES})
  target_link_libraries(_core PRIVATE incremesh_core)
  install(TARGETS _core LIBRARY DESTINATION incremesh)
endif()

if(INCREMESH_CPP_TESTS)
  enable_testing()
  file(GLOB INCREMESH_CPP_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src_cpp/tests/*.cpp)
  foreach(src ${INCREMESH_CPP_TEST_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE incremesh_core)
    add_test(NAME ${name} COMMAND ${name})
  endforeach()
endif()

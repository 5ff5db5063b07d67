cmake_minimum_required(VERSION 3.20)
project(hexmpc VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(HEXMPC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HEXMPC_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HEXMPC_BUILD_BENCH "Build the Google Benchmark microbenchmarks" ON)
option(HEXMPC_FUZZ "Build the libFuzzer target hexmpc_fuzz_scenario, everything with ASan and UBSan (clang only)" OFF)
option(HEXMPC_BUILD_PYTHON
  "Build the Python module hexmpc when pybind11-dev, pybind11-json-dev, python3-dev and python3-numpy are found (off under the sanitizers)" ON)
set(HEXMPC_MARCH "" CACHE STRING
  "Target CPU for -march= (e.g. native, x86-64-v3); empty: the compiler's portable default. The binary then runs only on such CPUs")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(SUNDIALS REQUIRED COMPONENTS cvode)
find_package(NLopt REQUIRED)
find_package(Threads REQUIRED)

# SUNDIALS 6.4 (Debian 12) exports SUNDIALS::cvode_shared; newer releases also SUNDIALS::cvode.
if(TARGET SUNDIALS::cvode)
  set(HEXMPC_CVODE SUNDIALS::cvode)
else()
  set(HEXMPC_CVODE SUNDIALS::cvode_shared)
endif()

add_compile_options(-Wall -Wextra)
string(TOUPPER "${CMAKE_BUILD_TYPE}" HEXMPC_BUILD_TYPE_UPPER)
set(HEXMPC_EXTRA_FLAGS "-Wall -Wextra")
# Position-independent code everywhere, so the installed libraries link into shared objects (the
# Python module, a ROS plugin). Without semantic interposition GCC optimises across the
# functions of a library as it does for an executable (Debian's compilers build PIE by default).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
string(APPEND HEXMPC_EXTRA_FLAGS " -fPIC")
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-fno-semantic-interposition)
  string(APPEND HEXMPC_EXTRA_FLAGS " -fno-semantic-interposition")
endif()
option(HEXMPC_KERNEL_CLONES "Compile the hot kernels for x86-64 and AVX2 (without FMA: the same results) and pick one at start-up (src/solver/cpu_dispatch.hpp)" ON)
option(HEXMPC_KERNEL_FMA "The clone for x86-64-v3 (AVX2 with FMA) instead: about native speed, but the last bits, and fragile outcomes, then depend on the CPU" OFF)
if(HEXMPC_KERNEL_CLONES)
  add_compile_definitions(HEXMPC_KERNEL_CLONES_REQUESTED)
  string(APPEND HEXMPC_EXTRA_FLAGS " -DHEXMPC_KERNEL_CLONES_REQUESTED")
  if(HEXMPC_KERNEL_FMA)
    add_compile_definitions(HEXMPC_KERNEL_FMA_REQUESTED)
    string(APPEND HEXMPC_EXTRA_FLAGS " -DHEXMPC_KERNEL_FMA_REQUESTED")
  endif()
endif()
if(NOT HEXMPC_MARCH STREQUAL "")
  if(NOT HEXMPC_MARCH MATCHES "^[A-Za-z0-9_.+-]+$")
    message(FATAL_ERROR "HEXMPC_MARCH: expected a CPU name for -march= such as native or x86-64-v3, got \"${HEXMPC_MARCH}\"")
  endif()
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag("-march=${HEXMPC_MARCH}" HEXMPC_MARCH_ACCEPTED_${HEXMPC_MARCH})
  if(NOT HEXMPC_MARCH_ACCEPTED_${HEXMPC_MARCH})
    message(FATAL_ERROR "HEXMPC_MARCH: ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} does not accept -march=${HEXMPC_MARCH}; "
      "use a CPU name it knows (native, x86-64-v2, x86-64-v3, ...) or leave HEXMPC_MARCH empty")
  endif()
  add_compile_options(-march=${HEXMPC_MARCH})
  add_compile_definitions(HEXMPC_SINGLE_TARGET)  # one copy of the kernels (solver/cpu_dispatch.hpp)
  string(APPEND HEXMPC_EXTRA_FLAGS " -march=${HEXMPC_MARCH}")
endif()
if(HEXMPC_SANITIZE)
  string(APPEND HEXMPC_EXTRA_FLAGS " -fsanitize=address,undefined")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(HEXMPC_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HEXMPC_FUZZ needs clang and libFuzzer: -DCMAKE_CXX_COMPILER=clang++-14 (scripts/setup.sh installs them)")
  endif()
  string(APPEND HEXMPC_EXTRA_FLAGS " -fsanitize=fuzzer-no-link,address,undefined")
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# One static library per layer, bottom up (README "Layout"): hexmpc_model, hexmpc_ocp, ...,
# hexmpc_app. Each links only the layer below it, and each compiles against an include tree of its
# own, build/layer-include/<layer>, that holds links to its own and the lower layers' directories
# of src/ and nothing above: an upward #include "io/..." from sim/ fails to compile. (A header no
# lower-layer source includes escapes that check; tests/layering.sh greps every file as well.)
set(HEXMPC_LAYERS model ocp solver equilibrium sim io batch app)
set(HEXMPC_LAYERS_BELOW "")
set(HEXMPC_PREVIOUS_LAYER "")
foreach(layer IN LISTS HEXMPC_LAYERS)
  list(APPEND HEXMPC_LAYERS_BELOW ${layer})
  set(include_root ${CMAKE_BINARY_DIR}/layer-include/${layer})
  file(MAKE_DIRECTORY ${include_root})
  foreach(visible IN LISTS HEXMPC_LAYERS_BELOW)
    if(NOT EXISTS ${include_root}/${visible})
      file(CREATE_LINK ${CMAKE_SOURCE_DIR}/src/${visible} ${include_root}/${visible} SYMBOLIC)
    endif()
  endforeach()
  file(GLOB layer_sources CONFIGURE_DEPENDS src/${layer}/*.cpp)
  list(FILTER layer_sources EXCLUDE REGEX ".*/app/main\\.cpp$")
  add_library(hexmpc_${layer} STATIC ${layer_sources})
  # Installed, the headers sit in include/hexmpc/<layer>/ (cmake/install.cmake).
  target_include_directories(hexmpc_${layer} PUBLIC $<BUILD_INTERFACE:${include_root}> $<INSTALL_INTERFACE:include/hexmpc>)
  set_target_properties(hexmpc_${layer} PROPERTIES EXPORT_NAME ${layer})
  if(HEXMPC_PREVIOUS_LAYER)
    target_link_libraries(hexmpc_${layer} PUBLIC hexmpc_${HEXMPC_PREVIOUS_LAYER})
  endif()
  set(HEXMPC_PREVIOUS_LAYER ${layer})
endforeach()
# What each layer needs from outside. JSON_DIAGNOSTICS changes nlohmann-json's layout, so it is set
# for every layer alike (on the lowest).
target_compile_definitions(hexmpc_model PUBLIC JSON_DIAGNOSTICS=1)
target_link_libraries(hexmpc_model PUBLIC Eigen3::Eigen)
# An instrumented library needs the sanitizers' runtime wherever it is linked (also when installed).
if(HEXMPC_SANITIZE OR HEXMPC_FUZZ)
  target_link_options(hexmpc_model INTERFACE -fsanitize=address,undefined)
endif()
target_link_libraries(hexmpc_equilibrium PUBLIC NLopt::nlopt)
target_link_libraries(hexmpc_sim PUBLIC ${HEXMPC_CVODE})
target_link_libraries(hexmpc_io PUBLIC nlohmann_json::nlohmann_json)
target_compile_definitions(hexmpc_io PUBLIC
  HEXMPC_VERSION="${PROJECT_VERSION}"
  HEXMPC_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  HEXMPC_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
  HEXMPC_CXX_FLAGS="${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${HEXMPC_BUILD_TYPE_UPPER}} ${HEXMPC_EXTRA_FLAGS}")
target_link_libraries(hexmpc_batch PUBLIC Threads::Threads)
target_link_libraries(hexmpc_app PUBLIC CLI11::CLI11)
target_compile_definitions(hexmpc_app PRIVATE HEXMPC_SOURCE_SCRIPTS_DIR="${CMAKE_SOURCE_DIR}/scripts")  # run --plot
# Everything below app/, for the microbenchmarks, the fuzz target, the Python module and the tests
# that need no CLI; installed as hexmpc::core (find_package(hexmpc)).
add_library(hexmpc_core INTERFACE)
target_link_libraries(hexmpc_core INTERFACE hexmpc_batch)
set_target_properties(hexmpc_core PROPERTIES EXPORT_NAME core)
add_library(hexmpc::core ALIAS hexmpc_core)

# GCC 12-14 at -O3 report false -Warray-bounds positives inside nlohmann-json's set_parents() when
# JSON_DIAGNOSTICS is on (nlohmann/json issues 3808 and 4819; fixed in GCC 15). Silence exactly
# that warning, only in the files that build JSON, and only for GCC before 15.
function(hexmpc_json_sources)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 15)
    set_source_files_properties(${ARGN} PROPERTIES COMPILE_OPTIONS "-Wno-array-bounds")
  endif()
endfunction()
file(GLOB_RECURSE HEXMPC_JSON_SOURCES CONFIGURE_DEPENDS src/io/*.cpp src/batch/*.cpp src/app/*.cpp
  tests/io/*.cpp tests/app/*.cpp tests/batch/*.cpp tests/integration/*.cpp
  tests/equilibrium/test_cmd_*.cpp)
hexmpc_json_sources(${HEXMPC_JSON_SOURCES})

add_executable(hexmpc src/app/main.cpp)
target_link_libraries(hexmpc PRIVATE hexmpc_app)
set_target_properties(hexmpc PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

if(HEXMPC_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  file(GLOB_RECURSE HEXMPC_TEST_SOURCES CONFIGURE_DEPENDS tests/*.cpp)
  # The no-allocation test is a binary of its own, its translation unit linked first: it arms
  # Eigen's malloc check in its own instantiations, and in a shared binary the linker may keep
  # another test's unchecked copy of the same template (its positive control catches that).
  list(FILTER HEXMPC_TEST_SOURCES EXCLUDE REGEX ".*/test_cgmres_no_malloc\\.cpp$")
  list(FILTER HEXMPC_TEST_SOURCES EXCLUDE REGEX ".*/tests/install/.*")  # an outside project (install_find_package)
  # The solver's memory test counts the bytes its construction asks malloc for, with malloc and
  # operator new replaced in its own binary.
  list(FILTER HEXMPC_TEST_SOURCES EXCLUDE REGEX ".*/test_solver_memory\\.cpp$")
  list(FILTER HEXMPC_TEST_SOURCES EXCLUDE REGEX ".*/support/new_via_malloc\\.cpp$")  # theirs alone
  add_executable(hexmpc_memory_tests tests/solver/test_solver_memory.cpp tests/support/new_via_malloc.cpp)
  target_include_directories(hexmpc_memory_tests PRIVATE tests)
  target_link_libraries(hexmpc_memory_tests PRIVATE hexmpc_core GTest::gtest GTest::gtest_main)
  target_compile_definitions(hexmpc_memory_tests PRIVATE HEXMPC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(hexmpc_memory_tests DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES PROPERTIES LABELS unit)
  add_executable(hexmpc_no_malloc_tests tests/solver/test_cgmres_no_malloc.cpp tests/support/new_via_malloc.cpp)
  target_include_directories(hexmpc_no_malloc_tests PRIVATE tests)
  target_link_libraries(hexmpc_no_malloc_tests PRIVATE hexmpc_core GTest::gtest GTest::gtest_main)
  gtest_discover_tests(hexmpc_no_malloc_tests DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES PROPERTIES LABELS unit)
  add_executable(hexmpc_tests ${HEXMPC_TEST_SOURCES})
  target_include_directories(hexmpc_tests PRIVATE tests)
  target_link_libraries(hexmpc_tests PRIVATE hexmpc_app GTest::gtest GTest::gtest_main)
  target_compile_definitions(hexmpc_tests PRIVATE
    HEXMPC_SOURCE_DIR="${CMAKE_SOURCE_DIR}" HEXMPC_BINARY="$<TARGET_FILE:hexmpc>")
  add_dependencies(hexmpc_tests hexmpc)
  # Fast unit tests carry the label "unit"; the closed-loop runs of tests/integration (the seven
  # cases, 20 s each, and the Sec. 5 experiment, 16 s each) carry "long" (ctest -L unit runs only
  # the fast ones, ctest -L long the others).
  gtest_discover_tests(hexmpc_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "-SevenCases/*:Experiment/*" NO_PRETTY_VALUES
    PROPERTIES LABELS unit)
  gtest_discover_tests(hexmpc_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "SevenCases/*:Experiment/*" TEST_SUFFIX ".long"
    NO_PRETTY_VALUES PROPERTIES LABELS long TIMEOUT 900)
  add_test(NAME layering COMMAND bash ${CMAKE_SOURCE_DIR}/tests/layering.sh ${CMAKE_SOURCE_DIR}/src)
  set_tests_properties(layering PROPERTIES LABELS unit)
  # The same rule for every header, each preprocessed with only its layer's include tree.
  set(HEXMPC_EXTERNAL_INCLUDES "")
  foreach(dependency Eigen3::Eigen nlohmann_json::nlohmann_json NLopt::nlopt CLI11::CLI11 ${HEXMPC_CVODE})
    if(TARGET ${dependency})
      get_target_property(dirs ${dependency} INTERFACE_INCLUDE_DIRECTORIES)
      if(dirs)
        foreach(dir IN LISTS dirs)
          string(APPEND HEXMPC_EXTERNAL_INCLUDES " -I${dir}")
        endforeach()
      endif()
    endif()
  endforeach()
  add_test(NAME layer_headers COMMAND bash ${CMAKE_SOURCE_DIR}/tests/cmake/test_layer_headers.sh
    ${CMAKE_SOURCE_DIR}/src ${CMAKE_BINARY_DIR}/layer-include ${CMAKE_CXX_COMPILER} "${HEXMPC_EXTERNAL_INCLUDES}")
  set_tests_properties(layer_headers PROPERTIES LABELS unit TIMEOUT 300)
  add_test(NAME cmake_march_option COMMAND bash ${CMAKE_SOURCE_DIR}/tests/cmake/test_march_option.sh
    ${CMAKE_SOURCE_DIR} ${CMAKE_CXX_COMPILER})
  set_tests_properties(cmake_march_option PROPERTIES LABELS unit TIMEOUT 120)
  # Figures and the paper report (scripts/): skipped (77) only without python3 + numpy + matplotlib.
  add_test(NAME plot_scripts COMMAND bash ${CMAKE_SOURCE_DIR}/tests/scripts/python_test.sh
    ${CMAKE_SOURCE_DIR}/tests/scripts/test_plot_scripts.py ${CMAKE_SOURCE_DIR} $<TARGET_FILE:hexmpc>)
  add_test(NAME reproduce_paper_quick COMMAND bash ${CMAKE_SOURCE_DIR}/tests/scripts/test_reproduce_quick.sh
    ${CMAKE_SOURCE_DIR} $<TARGET_FILE:hexmpc> ${CMAKE_BINARY_DIR}/reproduce-quick)
  set_tests_properties(plot_scripts reproduce_paper_quick PROPERTIES LABELS unit SKIP_RETURN_CODE 77 TIMEOUT 600)
  # cmake --install, then an outside project built with find_package(hexmpc) runs one update.
  add_test(NAME install_find_package COMMAND bash ${CMAKE_SOURCE_DIR}/tests/install/test_install.sh
    ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR} $<TARGET_FILE:hexmpc> ${CMAKE_BINARY_DIR}/install-test)
  set_tests_properties(install_find_package PROPERTIES LABELS unit TIMEOUT 600)
endif()

if(HEXMPC_BUILD_BENCH)
  find_package(benchmark QUIET)
  file(GLOB HEXMPC_BENCH_SOURCES CONFIGURE_DEPENDS bench/*.cpp)
  if(benchmark_FOUND AND HEXMPC_BENCH_SOURCES)
    add_executable(hexmpc_microbench ${HEXMPC_BENCH_SOURCES})
    target_link_libraries(hexmpc_microbench PRIVATE hexmpc_core benchmark::benchmark)
    target_compile_definitions(hexmpc_microbench PRIVATE HEXMPC_BENCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  endif()
endif()

# The Python module (bindings/python): build/python/hexmpc, tested by pytest through ctest.
include(cmake/python.cmake)
include(cmake/install.cmake)

# libFuzzer: scenario and sweep parsing and validation (fuzz/README.md; scripts/ci-sanitize.sh runs it).
if(HEXMPC_FUZZ)
  add_executable(hexmpc_fuzz_scenario fuzz/fuzz_scenario.cpp)
  target_link_libraries(hexmpc_fuzz_scenario PRIVATE hexmpc_core)
  target_compile_definitions(hexmpc_fuzz_scenario PRIVATE HEXMPC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_link_options(hexmpc_fuzz_scenario PRIVATE -fsanitize=fuzzer)
endif()

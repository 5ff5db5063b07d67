# `cmake --install build [--prefix P]`: the hexmpc command, the libraries below app/ with their
# headers as the CMake package hexmpc (find_package(hexmpc) gives hexmpc::core), and the Python
# package when it was built.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(HEXMPC_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/hexmpc)
set(HEXMPC_INSTALLED_LAYERS model ocp solver equilibrium sim io batch)
install(TARGETS hexmpc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set(HEXMPC_INSTALLED_TARGETS hexmpc_core)
foreach(layer IN LISTS HEXMPC_INSTALLED_LAYERS)
  list(APPEND HEXMPC_INSTALLED_TARGETS hexmpc_${layer})
  install(DIRECTORY src/${layer}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hexmpc/${layer} FILES_MATCHING PATTERN "*.hpp")
endforeach()
install(TARGETS ${HEXMPC_INSTALLED_TARGETS} EXPORT hexmpcTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT hexmpcTargets NAMESPACE hexmpc:: DESTINATION ${HEXMPC_CMAKE_DIR})
configure_package_config_file(cmake/hexmpcConfig.cmake.in ${CMAKE_BINARY_DIR}/hexmpcConfig.cmake
  INSTALL_DESTINATION ${HEXMPC_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/hexmpcConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/hexmpcConfig.cmake ${CMAKE_BINARY_DIR}/hexmpcConfigVersion.cmake
  DESTINATION ${HEXMPC_CMAKE_DIR})

if(HEXMPC_PYTHON_MODULE)
  # lib/python3.X/dist-packages: on Debian's sys.path for the prefixes /usr/local and /usr (not
  # CMAKE_INSTALL_LIBDIR, which is lib/x86_64-linux-gnu under /usr).
  set(HEXMPC_PYTHON_INSTALL_DIR "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where cmake --install puts the Python package hexmpc, relative to the prefix")
  install(TARGETS hexmpc_python LIBRARY DESTINATION ${HEXMPC_PYTHON_INSTALL_DIR}/hexmpc)
  install(DIRECTORY bindings/python/hexmpc/ DESTINATION ${HEXMPC_PYTHON_INSTALL_DIR}/hexmpc FILES_MATCHING PATTERN "*.py")
endif()

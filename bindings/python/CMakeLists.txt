# The Python package hexmpc: the extension module hexmpc._hexmpc (these sources) and the pure-Python
# hexmpc/__init__.py, assembled in build/python/hexmpc so PYTHONPATH=build/python imports it.
file(GLOB HEXMPC_BINDING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# NO_EXTRAS: no link-time optimisation and no stripping (the libraries below are not built for LTO).
pybind11_add_module(hexmpc_python MODULE NO_EXTRAS ${HEXMPC_BINDING_SOURCES})
target_link_libraries(hexmpc_python PRIVATE hexmpc_core pybind11_json)
# The static libraries' symbols (Eigen, nlohmann-json, SUNDIALS instantiations) stay inside the
# module, so another extension built with other versions of them cannot clash with it.
target_link_options(hexmpc_python PRIVATE -Wl,--exclude-libs,ALL)
set(HEXMPC_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/hexmpc)
set_target_properties(hexmpc_python PROPERTIES OUTPUT_NAME _hexmpc LIBRARY_OUTPUT_DIRECTORY ${HEXMPC_PYTHON_PACKAGE_DIR})
hexmpc_json_sources(${HEXMPC_BINDING_SOURCES})
file(MAKE_DIRECTORY ${HEXMPC_PYTHON_PACKAGE_DIR})
file(GLOB HEXMPC_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/hexmpc/*.py)
foreach(f IN LISTS HEXMPC_PYTHON_FILES)
  get_filename_component(name ${f} NAME)
  if(NOT EXISTS ${HEXMPC_PYTHON_PACKAGE_DIR}/${name})
    file(CREATE_LINK ${f} ${HEXMPC_PYTHON_PACKAGE_DIR}/${name} SYMBOLIC)
  endif()
endforeach()

# Python module ompl_grasp: the C++ core ompl_grasp._core (bindings.cpp, one translation unit) and the pure-Python
# package (ompl_grasp/__init__.py, ompl_grasp/sweep.py). The build tree holds an importable package:
#   PYTHONPATH=<build>/python /usr/bin/python3 -c "import ompl_grasp"
# (the .py files are symlinks to the sources). Installed to ${OMPL_GRASP_PYTHON_INSTALL_DIR}/ompl_grasp.
# Default: where Debian's python3 looks (sys.path): /usr/lib/python3/dist-packages for the prefix /usr, else
# <prefix>/lib/python3.X/dist-packages (e.g. /usr/local/lib/python3.11/dist-packages)
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(_ompl_grasp_py_dir "lib/python3/dist-packages")
else()
  set(_ompl_grasp_py_dir "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages")
endif()
set(OMPL_GRASP_PYTHON_INSTALL_DIR "${_ompl_grasp_py_dir}" CACHE STRING
  "Where the ompl_grasp Python package is installed (relative to CMAKE_INSTALL_PREFIX)")
set(OMPL_GRASP_PYTHON_FILES ompl_grasp/__init__.py ompl_grasp/sweep.py)

# NO_EXTRAS: no LTO (build time: CI has 2 cores); symbols stay hidden (pybind11's default visibility)
pybind11_add_module(ompl_grasp_python MODULE NO_EXTRAS bindings.cpp)
target_link_libraries(ompl_grasp_python PRIVATE ompl_grasp_tools)
target_compile_options(ompl_grasp_python PRIVATE -Wall -Wextra)
set_target_properties(ompl_grasp_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/ompl_grasp)
file(RELATIVE_PATH _ompl_grasp_py_rpath "/${OMPL_GRASP_PYTHON_INSTALL_DIR}/ompl_grasp" "/${CMAKE_INSTALL_LIBDIR}")
set_target_properties(ompl_grasp_python PROPERTIES INSTALL_RPATH "$ORIGIN/${_ompl_grasp_py_rpath}")

foreach(f ${OMPL_GRASP_PYTHON_FILES})
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/ompl_grasp)
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${f} ${CMAKE_CURRENT_BINARY_DIR}/${f} COPY_ON_ERROR SYMBOLIC)
endforeach()

install(TARGETS ompl_grasp_python LIBRARY DESTINATION ${OMPL_GRASP_PYTHON_INSTALL_DIR}/ompl_grasp)
install(FILES ${OMPL_GRASP_PYTHON_FILES} DESTINATION ${OMPL_GRASP_PYTHON_INSTALL_DIR}/ompl_grasp)

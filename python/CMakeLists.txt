# The Python package `hquad`: the compiled extension `_hquad` and the pure
# Python files beside it, gathered in build/python/hquad/ so that
# PYTHONPATH=build/python imports it from the build tree; `cmake --install`
# copies the same folder into the interpreter's site-packages.
file(GLOB _py_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(_hquad MODULE ${_py_src})
target_link_libraries(_hquad PRIVATE hquad::hquad)
set(HQUAD_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/hquad)
set_target_properties(_hquad PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${HQUAD_PYTHON_PACKAGE_DIR})

file(GLOB _py_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/hquad/*)
set(_py_copies)
foreach(_f ${_py_files})
  get_filename_component(_name ${_f} NAME)
  add_custom_command(OUTPUT ${HQUAD_PYTHON_PACKAGE_DIR}/${_name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${_f} ${HQUAD_PYTHON_PACKAGE_DIR}/${_name}
                     DEPENDS ${_f})
  list(APPEND _py_copies ${HQUAD_PYTHON_PACKAGE_DIR}/${_name})
endforeach()
add_custom_target(hquad_python_files ALL DEPENDS ${_py_copies})
add_dependencies(_hquad hquad_python_files)

# Where `cmake --install` puts the package unless set: the interpreter's
# platform site-packages for local installs (sysconfig's platlib; on Debian
# /usr/local/lib/python3.X/dist-packages, not the packaged modules' folder).
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                OUTPUT_VARIABLE _platlib OUTPUT_STRIP_TRAILING_WHITESPACE)
set(HQUAD_PYTHON_INSTALL_DIR "${_platlib}" CACHE PATH "Folder the hquad Python package is installed into")
install(TARGETS _hquad LIBRARY DESTINATION ${HQUAD_PYTHON_INSTALL_DIR}/hquad)
install(FILES ${_py_files} DESTINATION ${HQUAD_PYTHON_INSTALL_DIR}/hquad)

# The Python module `bccvol` (docs/DESIGN.md §python) for the interpreter the top level found
# (Debian's /usr/bin/python3, with python3-numpy and pybind11-dev), into build/python:
# PYTHONPATH=build/python imports it.
pybind11_add_module(bccvol_python module.cpp py_volume.cpp py_operations.cpp)
set_target_properties(bccvol_python PROPERTIES OUTPUT_NAME bccvol LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(bccvol_python PRIVATE bccvol_lib)
# A volume read from a .vdb goes through the guarded reader's child, found next to the program
# (python3 here) or at its build path: build it with the module.
add_dependencies(bccvol_python bccvol-vdb-reader)

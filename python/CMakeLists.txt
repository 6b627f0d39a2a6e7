# The Python module `formsim` (pybind11): build/python/formsim, importable
# with PYTHONPATH=build/python; `cmake --install` puts it beside the
# interpreter's other packages.
pybind11_add_module(_formsim MODULE NO_EXTRAS formsim_module.cpp)
target_link_libraries(_formsim PRIVATE formsim_engine formsim_scenes formsim_sweep)
if(FORMSIM_UI)
  target_link_libraries(_formsim PRIVATE formsim_ui)
  target_compile_definitions(_formsim PRIVATE FORMSIM_PY_RENDER)
endif()
set_target_properties(_formsim PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/formsim)
configure_file(formsim/__init__.py ${CMAKE_BINARY_DIR}/python/formsim/__init__.py COPYONLY)

set(FORMSIM_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE PATH
    "Where cmake --install puts the Python package formsim")
install(TARGETS _formsim LIBRARY DESTINATION ${FORMSIM_PYTHON_INSTALL_DIR}/formsim)
install(FILES formsim/__init__.py DESTINATION ${FORMSIM_PYTHON_INSTALL_DIR}/formsim)

# The Python package `certgrasp`: python/certgrasp/*.py around the compiled extension
# certgrasp._certgrasp (pybind11; thin bindings over the library), assembled in
# <build>/python/certgrasp/ (import it with <build>/python on sys.path) and installed into
# CERTGRASP_PYTHON_INSTALL_DIR. `certgrasp render` runs `python3 -m certgrasp.render` with the
# package directory next to its executable on PYTHONPATH: <bin>/python/ (build tree), then
# <bin>/../CERTGRASP_PYTHON_INSTALL_DIR (installed). Interpreter and pybind11 are found by
# cmake/certgrasp-python.cmake (Debian's /usr/bin/python3 by default).
include(GNUInstallDirs)

if(Python_VERSION_MAJOR)
  set(_certgrasp_python_dir "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages")
else()
  set(_certgrasp_python_dir "lib/python3/dist-packages")
endif()
set(CERTGRASP_PYTHON_INSTALL_DIR "${_certgrasp_python_dir}"
    CACHE STRING "Where `cmake --install` puts the Python package certgrasp (relative to the prefix)")

set(CERTGRASP_PYTHON_SOURCES certgrasp/__init__.py certgrasp/render.py certgrasp/dataset.py)
foreach(f IN LISTS CERTGRASP_PYTHON_SOURCES)
  configure_file(${f} "${CMAKE_CURRENT_BINARY_DIR}/${f}" COPYONLY)
endforeach()
list(TRANSFORM CERTGRASP_PYTHON_SOURCES PREPEND "${CMAKE_CURRENT_SOURCE_DIR}/")
install(FILES ${CERTGRASP_PYTHON_SOURCES} DESTINATION "${CERTGRASP_PYTHON_INSTALL_DIR}/certgrasp")
file(RELATIVE_PATH CERTGRASP_PYTHON_PACKAGE_RELATIVE "/prefix/${CMAKE_INSTALL_BINDIR}"
     "/prefix/${CERTGRASP_PYTHON_INSTALL_DIR}")
if(Python_EXECUTABLE)
  set(CERTGRASP_RENDER_PYTHON "${Python_EXECUTABLE}")
else()
  set(CERTGRASP_RENDER_PYTHON /usr/bin/python3)
endif()
target_compile_definitions(certgrasp_cli PRIVATE
  CERTGRASP_PYTHON_PACKAGE_INSTALLED="${CERTGRASP_PYTHON_PACKAGE_RELATIVE}"
  CERTGRASP_RENDER_PYTHON="${CERTGRASP_RENDER_PYTHON}")

if(NOT CERTGRASP_BUILD_PYTHON)
  return()
endif()

if(CERTGRASP_BUILD_TESTS)
  # The PNG of `certgrasp render` read back with matplotlib; skipped (77) without matplotlib.
  # Only with the Python package, which render needs.
  add_test(NAME render_png
           COMMAND "${CERTGRASP_RENDER_PYTHON}" test_render.py
           WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/tests")
  set_tests_properties(render_png PROPERTIES
    TIMEOUT 600
    SKIP_RETURN_CODE 77
    LABELS python
    ENVIRONMENT "CERTGRASP_CLI=$<TARGET_FILE:certgrasp_cli>;CERTGRASP_PYTHON_DIR=${CMAKE_CURRENT_BINARY_DIR};CERTGRASP_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
endif()

find_package(pybind11 2.6 CONFIG REQUIRED)

# NO_EXTRAS: no LTO / stripping (the library itself is not built with LTO; faster links).
pybind11_add_module(certgrasp_python MODULE NO_EXTRAS certgrasp_py.cpp)
set_target_properties(certgrasp_python PROPERTIES
  OUTPUT_NAME _certgrasp
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/certgrasp")
target_compile_options(certgrasp_python PRIVATE -Wall -Wextra)
target_compile_definitions(certgrasp_python PRIVATE CERTGRASP_VERSION_STRING="${PROJECT_VERSION}")
target_link_libraries(certgrasp_python PRIVATE certgrasp)
install(TARGETS certgrasp_python LIBRARY DESTINATION "${CERTGRASP_PYTHON_INSTALL_DIR}/certgrasp")

# Type stubs (.pyi, with the PEP 561 marker py.typed), made after the module by make_stubs.py
# (mypy's stubgen, Debian's python3-mypy, plus the keyword-only signatures stubgen cannot read) and
# shipped next to the sources. Without mypy the package is built without stubs.
execute_process(COMMAND "${Python_EXECUTABLE}" -c "import mypy.stubgen"
                RESULT_VARIABLE _certgrasp_no_stubgen OUTPUT_QUIET ERROR_QUIET)
if(_certgrasp_no_stubgen EQUAL 0)
  set(_stub_dir "${CMAKE_CURRENT_BINARY_DIR}/stubs")
  set(_package "${CMAKE_CURRENT_BINARY_DIR}/certgrasp")
  set(_stubs "${_package}/_certgrasp.pyi" "${_package}/__init__.pyi" "${_package}/render.pyi" "${_package}/dataset.pyi")
  add_custom_command(
    OUTPUT ${_stubs} "${_package}/py.typed"
    COMMAND "${CMAKE_COMMAND}" -E env PYTHONDONTWRITEBYTECODE=1
            "${Python_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/make_stubs.py" "${CMAKE_CURRENT_BINARY_DIR}" "${_stub_dir}"
    COMMAND "${CMAKE_COMMAND}" -E copy "${_stub_dir}/certgrasp/_certgrasp.pyi" "${_stub_dir}/certgrasp/__init__.pyi"
            "${_stub_dir}/certgrasp/render.pyi" "${_stub_dir}/certgrasp/dataset.pyi" "${_package}/"
    COMMAND "${CMAKE_COMMAND}" -E touch "${_package}/py.typed"
    DEPENDS certgrasp_python ${CERTGRASP_PYTHON_SOURCES} "${CMAKE_CURRENT_SOURCE_DIR}/make_stubs.py"
    COMMENT "Python type stubs (mypy stubgen)"
    VERBATIM)
  add_custom_target(certgrasp_python_stubs ALL DEPENDS ${_stubs})
  install(FILES ${_stubs} "${_package}/py.typed" DESTINATION "${CERTGRASP_PYTHON_INSTALL_DIR}/certgrasp")
else()
  message(STATUS "certgrasp: no mypy (Debian python3-mypy): the Python package is built without type stubs")
endif()

if(CERTGRASP_BUILD_TESTS AND CERTGRASP_SANITIZE)
  message(STATUS "certgrasp: python_bindings test not added in a sanitizer build "
                 "(the interpreter would need the sanitizer runtime preloaded)")
elseif(CERTGRASP_BUILD_TESTS)
  # Plain unittest (no pytest needed), with the interpreter the module was built for.
  add_test(NAME python_bindings
           COMMAND "${Python_EXECUTABLE}" -m unittest -v test_certgrasp
           WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/tests")
  # A notebook cell returning render_regions(...) shows the picture (a real IPython kernel);
  # skipped (77) without Debian's python3-nbclient and python3-ipykernel.
  add_test(NAME notebook_display
           COMMAND "${Python_EXECUTABLE}" test_notebook.py
           WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/tests")
  set_tests_properties(notebook_display PROPERTIES
    TIMEOUT 600
    SKIP_RETURN_CODE 77
    LABELS python
    ENVIRONMENT "CERTGRASP_PYTHON_DIR=${CMAKE_CURRENT_BINARY_DIR};CERTGRASP_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
  # certgrasp.dataset on a LocalCluster of 2 worker processes (a killed worker, a resume);
  # skipped (77) without Debian's python3-distributed.
  add_test(NAME dataset_dask
           COMMAND "${Python_EXECUTABLE}" test_dataset.py
           WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/tests")
  set_tests_properties(dataset_dask PROPERTIES
    TIMEOUT 600
    SKIP_RETURN_CODE 77
    LABELS python
    ENVIRONMENT "CERTGRASP_PYTHON_DIR=${CMAKE_CURRENT_BINARY_DIR};CERTGRASP_SOURCE_DIR=${PROJECT_SOURCE_DIR};CERTGRASP_TEST_DATA_DIR=${PROJECT_BINARY_DIR}/test-data;PYTHONDONTWRITEBYTECODE=1")
  # The command-line and Python snippets of docs/tutorial.md, run as written.
  add_test(NAME tutorial
           COMMAND "${Python_EXECUTABLE}" test_tutorial.py
           WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/tests")
  set_tests_properties(tutorial PROPERTIES
    TIMEOUT 600
    SKIP_RETURN_CODE 77
    LABELS python
    ENVIRONMENT "CERTGRASP_PYTHON_DIR=${CMAKE_CURRENT_BINARY_DIR};CERTGRASP_CLI=$<TARGET_FILE:certgrasp_cli>;CERTGRASP_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
  set_tests_properties(python_bindings PROPERTIES
    TIMEOUT 600
    LABELS python
    ENVIRONMENT "CERTGRASP_PYTHON_DIR=${CMAKE_CURRENT_BINARY_DIR};CERTGRASP_CLI=$<TARGET_FILE:certgrasp_cli>;CERTGRASP_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
endif()

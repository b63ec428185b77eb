# The render script certgrasp_render.py (run by `certgrasp render`, importable from Python) and
# the Python module `certgrasp` (pybind11): thin bindings over the library, built into
# <build>/python/ (import it with that directory on sys.path). Interpreter and pybind11 are found
# by cmake/certgrasp-python.cmake (Debian's /usr/bin/python3 by default).
include(GNUInstallDirs)

# The render script: copied next to the module in the build tree, installed into
# <prefix>/share/certgrasp/ (and next to the module). `certgrasp render` looks for it relative to
# its own executable: <bin>/python/ (build tree), then <bin>/../share/certgrasp/ (installed).
configure_file(certgrasp_render.py "${CMAKE_CURRENT_BINARY_DIR}/certgrasp_render.py" COPYONLY)
install(FILES certgrasp_render.py DESTINATION "${CMAKE_INSTALL_DATADIR}/certgrasp")
file(RELATIVE_PATH CERTGRASP_RENDER_SCRIPT_RELATIVE "/prefix/${CMAKE_INSTALL_BINDIR}"
     "/prefix/${CMAKE_INSTALL_DATADIR}/certgrasp/certgrasp_render.py")
if(Python_EXECUTABLE)
  set(CERTGRASP_RENDER_PYTHON "${Python_EXECUTABLE}")
else()
  set(CERTGRASP_RENDER_PYTHON /usr/bin/python3)
endif()
target_compile_definitions(certgrasp_cli PRIVATE
  CERTGRASP_RENDER_SCRIPT_INSTALLED="${CERTGRASP_RENDER_SCRIPT_RELATIVE}"
  CERTGRASP_RENDER_PYTHON="${CERTGRASP_RENDER_PYTHON}")

if(CERTGRASP_BUILD_TESTS)
  # The PNG of `certgrasp render` read back with matplotlib; skipped (77) without matplotlib.
  add_test(NAME render_png
           COMMAND "${CERTGRASP_RENDER_PYTHON}" test_render.py
           WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/tests")
  set_tests_properties(render_png PROPERTIES
    TIMEOUT 600
    SKIP_RETURN_CODE 77
    LABELS python
    ENVIRONMENT "CERTGRASP_CLI=$<TARGET_FILE:certgrasp_cli>;CERTGRASP_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
endif()

if(NOT CERTGRASP_BUILD_PYTHON)
  return()
endif()

find_package(pybind11 2.6 CONFIG REQUIRED)

# NO_EXTRAS: no LTO / stripping (the library itself is not built with LTO; faster links).
pybind11_add_module(certgrasp_python MODULE NO_EXTRAS certgrasp_py.cpp)
set_target_properties(certgrasp_python PROPERTIES
  OUTPUT_NAME certgrasp
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
target_compile_options(certgrasp_python PRIVATE -Wall -Wextra)
target_compile_definitions(certgrasp_python PRIVATE CERTGRASP_VERSION_STRING="${PROJECT_VERSION}")
target_link_libraries(certgrasp_python PRIVATE certgrasp)

# Installed next to the other files by `cmake --install` (relative to the prefix); the default is
# in the search path of Debian's python3 for the prefix /usr/local.
set(CERTGRASP_PYTHON_INSTALL_DIR
    "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where `cmake --install` puts the Python module (relative to the prefix)")
install(TARGETS certgrasp_python LIBRARY DESTINATION "${CERTGRASP_PYTHON_INSTALL_DIR}")
install(FILES certgrasp_render.py DESTINATION "${CERTGRASP_PYTHON_INSTALL_DIR}")

if(CERTGRASP_BUILD_TESTS AND CERTGRASP_SANITIZE)
  message(STATUS "certgrasp: python_bindings test not added in a sanitizer build "
                 "(the interpreter would need the sanitizer runtime preloaded)")
elseif(CERTGRASP_BUILD_TESTS)
  # Plain unittest (no pytest needed), with the interpreter the module was built for.
  add_test(NAME python_bindings
           COMMAND "${Python_EXECUTABLE}" -m unittest -v test_certgrasp
           WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/tests")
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

# Finds the interpreter and pybind11 for the Python module (python/) and sets
# CERTGRASP_PYBIND11_FOUND, the default of the option CERTGRASP_BUILD_PYTHON.
#
# The interpreter defaults to Debian's /usr/bin/python3: the first python3 on PATH may be another
# installation (pyenv, conda) that cannot import Debian's python3-numpy, and pybind11 must build
# the module for the interpreter that will import it. Override with -DPython_EXECUTABLE=...
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter the certgrasp module is built for")
endif()
set(CERTGRASP_PYBIND11_FOUND OFF)
find_package(Python 3.7 COMPONENTS Interpreter Development.Module QUIET)
if(Python_FOUND)
  # FindPython mode: pybind11 reuses the Python found above (Python_EXECUTABLE is honoured).
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG QUIET)
  if(pybind11_FOUND)
    set(CERTGRASP_PYBIND11_FOUND ON)
  endif()
endif()

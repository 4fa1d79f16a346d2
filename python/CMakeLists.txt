# The Python module `flatflight` (pybind11 + numpy), built against Debian's python3: inside the
# whole project, or alone (cmake -S python) against a flatflight installed by cmake --install,
# found by find_package (CMAKE_PREFIX_PATH); setup.py does the latter when FLATFLIGHT_PREFIX is set.
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.20)
  file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/../VERSION" FLATFLIGHT_VERSION LIMIT_COUNT 1)
  project(flatflight_python VERSION ${FLATFLIGHT_VERSION} LANGUAGES CXX)
  find_package(flatflight ${FLATFLIGHT_VERSION} EXACT CONFIG REQUIRED)
  set(FLATFLIGHT_PLOTLY_BUNDLE
      ${CMAKE_CURRENT_SOURCE_DIR}/plotlyjs/node_modules/plotly.js-gl3d-dist-min/plotly-gl3d.min.js)
endif()
set(FLATFLIGHT_PYTHON "/usr/bin/python3" CACHE FILEPATH "Python interpreter with numpy")
set(Python_EXECUTABLE ${FLATFLIGHT_PYTHON})
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
find_package(pybind11 CONFIG REQUIRED)

set(FLATFLIGHT_PY_DIR ${CMAKE_BINARY_DIR}/python/flatflight)
pybind11_add_module(_flatflight bindings.cpp)
target_link_libraries(_flatflight PRIVATE flatflight::flight flatflight::campaign
                                          flatflight::identification)
target_compile_definitions(_flatflight PRIVATE FLATFLIGHT_VERSION="${PROJECT_VERSION}")
set_target_properties(_flatflight PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${FLATFLIGHT_PY_DIR})
# The package's Python files beside the module, copied whenever one of them changes.
set(FLATFLIGHT_PY_FILES __init__.py identify.py plot.py plan_figures.py report.py animate.py course.py
                        campaign.py __init__.pyi py.typed)
list(TRANSFORM FLATFLIGHT_PY_FILES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/flatflight/
     OUTPUT_VARIABLE FLATFLIGHT_PY_SOURCES)
list(TRANSFORM FLATFLIGHT_PY_FILES PREPEND ${FLATFLIGHT_PY_DIR}/ OUTPUT_VARIABLE FLATFLIGHT_PY_COPIES)
# The report page's plotly.js beside report.py, when scripts/install-deps.sh fetched it.
if(EXISTS ${FLATFLIGHT_PLOTLY_BUNDLE})
  list(APPEND FLATFLIGHT_PY_SOURCES ${FLATFLIGHT_PLOTLY_BUNDLE})
  list(APPEND FLATFLIGHT_PY_COPIES ${FLATFLIGHT_PY_DIR}/plotly-gl3d.min.js)
endif()
add_custom_command(OUTPUT ${FLATFLIGHT_PY_COPIES}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${FLATFLIGHT_PY_DIR}
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${FLATFLIGHT_PY_SOURCES} ${FLATFLIGHT_PY_DIR}/
  DEPENDS ${FLATFLIGHT_PY_SOURCES})
add_custom_target(flatflight_python_files ALL DEPENDS ${FLATFLIGHT_PY_COPIES})

if(FLATFLIGHT_BUILD_TESTS AND TARGET flatflight)
  add_test(NAME python_tests
    COMMAND ${FLATFLIGHT_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_tests PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;FLATFLIGHT_BIN=$<TARGET_FILE:flatflight>;FLATFLIGHT_SOURCE=${CMAKE_SOURCE_DIR}"
    TIMEOUT 900)
  # pip install . into a fresh venv: the module built again, against this build's libraries.
  add_test(NAME pip_install_into_venv
    COMMAND bash ${CMAKE_SOURCE_DIR}/tests/install/pip_test.sh ${CMAKE_SOURCE_DIR} ${FLATFLIGHT_PYTHON}
            ${CMAKE_BINARY_DIR})
  set_tests_properties(pip_install_into_venv PROPERTIES TIMEOUT 600)
  # The longest test starts first, beside the others: on two cores ctest's default order can
  # leave it alone at the end.
  set_tests_properties(python_tests PROPERTIES COST 500)
endif()

# cmake --install: the package where the interpreter looks for it under the install prefix
# (Debian's python3 reads PREFIX/lib/python3.X/dist-packages for /usr/local; other
# interpreters site-packages).
execute_process(
  COMMAND ${FLATFLIGHT_PYTHON} -c
    "import sys, sysconfig; print('lib/python%d.%d/%s' % (sys.version_info[0], sys.version_info[1], 'dist-packages' if sysconfig.get_default_scheme() == 'posix_local' else 'site-packages'))"
  OUTPUT_VARIABLE FLATFLIGHT_DEFAULT_PYDIR OUTPUT_STRIP_TRAILING_WHITESPACE)
set(FLATFLIGHT_PYTHON_INSTALL_DIR "${FLATFLIGHT_DEFAULT_PYDIR}" CACHE STRING
    "where cmake --install puts the flatflight package, relative to the prefix")
install(TARGETS _flatflight LIBRARY DESTINATION ${FLATFLIGHT_PYTHON_INSTALL_DIR}/flatflight)
install(FILES ${FLATFLIGHT_PY_SOURCES} DESTINATION ${FLATFLIGHT_PYTHON_INSTALL_DIR}/flatflight)

# PDFRAC unit tests: the LAMMPS-free physics core, and the LAMMPS styles through the
# C++ API. Every test asserts physics, a conservation law, peri/pmb on the same input,
# 1-vs-2-rank agreement, or an ERROR message.
find_package(GTest REQUIRED)
find_package(MPI REQUIRED)
include(GoogleTest)

file(GLOB CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/test_*.cpp)
add_executable(test_core ${CORE_TESTS})
target_link_libraries(test_core PRIVATE pdfrac_core GTest::gtest GTest::gtest_main)
gtest_discover_tests(test_core TEST_PREFIX "core.")

# LAMMPS-level tests: one executable per file, each test a ctest case
set(PDFRAC_TEST_ENV "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
file(GLOB LMP_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lammps/test_*.cpp)
foreach(src ${LMP_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src} ${CMAKE_CURRENT_SOURCE_DIR}/lammps/lmp_fixture.cpp)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/lammps ${PDFRAC_DIR}/src ${LAMMPS_SOURCE_DIR}/src/PLUGIN
    ${LAMMPS_STYLE_HEADERS_DIR})
  target_compile_definitions(${name} PRIVATE ${PDFRAC_DEFINITIONS}
    PDFRAC_PLUGIN_PATH="$<$<TARGET_EXISTS:pdfracplugin>:$<TARGET_FILE:pdfracplugin>>"
    PDFRAC_FOREIGN_PLUGIN_PATH="$<$<TARGET_EXISTS:pdfrac_test_foreign_loader>:$<TARGET_FILE:pdfrac_test_foreign_loader>>")
  target_link_libraries(${name} PRIVATE lammps GTest::gtest MPI::MPI_CXX)
  gtest_discover_tests(${name} TEST_PREFIX "lammps." DISCOVERY_TIMEOUT 120
    PROPERTIES ENVIRONMENT "${PDFRAC_TEST_ENV}")
endforeach()

# tests that need two MPI ranks: the executable runs the scene on 1 rank and on 2 and
# compares; launched through mpirun
find_program(MPIEXEC_PROGRAM NAMES mpirun mpiexec)
file(GLOB MPI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mpi/test_*.cpp)
foreach(src ${MPI_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src} ${CMAKE_CURRENT_SOURCE_DIR}/lammps/lmp_fixture.cpp)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/lammps ${PDFRAC_DIR}/src ${LAMMPS_SOURCE_DIR}/src/PLUGIN
    ${LAMMPS_STYLE_HEADERS_DIR})
  target_compile_definitions(${name} PRIVATE ${PDFRAC_DEFINITIONS})
  target_link_libraries(${name} PRIVATE lammps GTest::gtest MPI::MPI_CXX)
  # an ERROR on one rank ends the job at once (the other would wait for it until the timeout)
  add_test(NAME mpi.${name} COMMAND ${MPIEXEC_PROGRAM} -np 2 --oversubscribe $<TARGET_FILE:${name}>
    --gtest_catch_exceptions=0)
  set_tests_properties(mpi.${name} PROPERTIES ENVIRONMENT "${PDFRAC_TEST_ENV}" TIMEOUT 600)
endforeach()

# load balance of a graded node set by its bonds on 3 ranks as well (an odd split of the box)
if(TARGET test_graded_balance)
  add_test(NAME mpi.test_graded_balance_3ranks COMMAND ${MPIEXEC_PROGRAM} -np 3 --oversubscribe
    $<TARGET_FILE:test_graded_balance> --gtest_catch_exceptions=0)
  set_tests_properties(mpi.test_graded_balance_3ranks PROPERTIES ENVIRONMENT "${PDFRAC_TEST_ENV}"
    TIMEOUT 600)
endif()

# the speed-accuracy trade tool end to end on a tiny crack-branching scene (tools/pdtrade)
find_program(BASH_PROGRAM bash)
add_test(NAME tools.pdtrade COMMAND ${BASH_PROGRAM} ${PDFRAC_DIR}/tools/pdtrade/test_pdtrade.sh)
set_tests_properties(tools.pdtrade PROPERTIES TIMEOUT 600
  ENVIRONMENT "${PDFRAC_TEST_ENV};LMP=$<TARGET_FILE:lmp>")

# the lamina scaling-factor table of the package's actual families, checked against the
# closed forms for phi = 0 / 90 degrees (tools/lamina_scale_table.py)
find_program(PYTHON_PROGRAM NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
add_test(NAME tools.lamina_scale_table COMMAND ${PYTHON_PROGRAM}
  ${PDFRAC_DIR}/tools/lamina_scale_table.py --m 3,4,5,6,7,8 --phi 0,90)
set_tests_properties(tools.lamina_scale_table PROPERTIES TIMEOUT 300
  ENVIRONMENT "${PDFRAC_TEST_ENV};LMP=$<TARGET_FILE:lmp>")

# the lmp executable keeps an ERROR in redirected output and in log.lammps, for an error of
# one rank (an abort) and of all ranks, on 1 and 2 ranks (src/main/lmp_main.cpp)
add_test(NAME lmp.errors_reach_output COMMAND ${BASH_PROGRAM}
  ${CMAKE_CURRENT_SOURCE_DIR}/lmp/test_errors_reach_output.sh)
set_tests_properties(lmp.errors_reach_output PROPERTIES TIMEOUT 120
  ENVIRONMENT "${PDFRAC_TEST_ENV};LMP=$<TARGET_FILE:lmp>;MPIRUN=${MPIEXEC_PROGRAM}")

# the plugins of this checkout's builds for the other LAMMPS versions (tools/build.sh --lammps
# ...), each loaded into this lmp: an ERROR naming both versions (skipped when there is none)
if(PDFRAC_BUILD_PLUGIN)
  add_test(NAME plugin.other_versions_are_refused COMMAND ${BASH_PROGRAM}
    ${CMAKE_CURRENT_SOURCE_DIR}/plugin/test_other_versions.sh)
  set_tests_properties(plugin.other_versions_are_refused PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77
    ENVIRONMENT "${PDFRAC_TEST_ENV};LMP=$<TARGET_FILE:lmp>;OWN_PLUGIN=$<TARGET_FILE:pdfracplugin>;PDFRAC_DIR=${PDFRAC_DIR}")
endif()

# LAMMPS's Python module of this build (the tree's python/ folder, this liblammps.so)
add_test(NAME python.module_drives_pd_bond COMMAND ${PYTHON_PROGRAM}
  ${CMAKE_CURRENT_SOURCE_DIR}/python/test_python_module.py)
set_tests_properties(python.module_drives_pd_bond PROPERTIES TIMEOUT 120
  ENVIRONMENT "${PDFRAC_TEST_ENV};PYTHONPATH=${LAMMPS_SOURCE_DIR}/python;LD_LIBRARY_PATH=$<TARGET_FILE_DIR:lammps>")

# the misuse table (lammps/test_misuse_table.cpp) reads lammps/misuse/*.cases at run time; an
# edited or new .cases file relinks it, so that gtest_discover_tests lists its cases again
if(TARGET test_misuse_table)
  file(GLOB PDFRAC_MISUSE_CASES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lammps/misuse/*.cases)
  target_compile_definitions(test_misuse_table PRIVATE
    PDFRAC_MISUSE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/lammps/misuse")
  set_property(TARGET test_misuse_table APPEND PROPERTY LINK_DEPENDS ${PDFRAC_MISUSE_CASES})
endif()

# the HTML documentation: Sphinx with warnings as errors, then every local link and image of
# the built tree (tools/build-docs.sh, tools/check_doc_links.py); only where Sphinx is installed
find_program(SPHINX_BUILD sphinx-build)
if(SPHINX_BUILD)
  add_test(NAME docs.html_builds_and_links_resolve COMMAND ${BASH_PROGRAM}
    ${PDFRAC_DIR}/tools/build-docs.sh ${CMAKE_CURRENT_BINARY_DIR}/doc-html)
  set_tests_properties(docs.html_builds_and_links_resolve PROPERTIES TIMEOUT 300
    ENVIRONMENT "SPHINX_BUILD=${SPHINX_BUILD}" FIXTURES_SETUP doc_html)
  # three pages in a real headless browser (Debian's chromium): each renders with its title
  # and every image loads (tools/check-docs-browser.sh)
  find_program(CHROMIUM NAMES chromium chromium-browser)
  if(CHROMIUM)
    add_test(NAME docs.pages_render_in_a_browser COMMAND ${BASH_PROGRAM}
      ${PDFRAC_DIR}/tools/check-docs-browser.sh ${CMAKE_CURRENT_BINARY_DIR}/doc-html)
    set_tests_properties(docs.pages_render_in_a_browser PROPERTIES TIMEOUT 300
      FIXTURES_REQUIRED doc_html SKIP_RETURN_CODE 77 ENVIRONMENT "CHROMIUM=${CHROMIUM}")
  endif()
endif()

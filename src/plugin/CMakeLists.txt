# The package as a LAMMPS plugin, in two files of one folder:
#  - pdfracplugin.so, what `plugin load` names: a loader that checks that the host is the
#    LAMMPS version it was built for (ERROR naming both otherwise), then opens
#  - pdfrac_styles.so, the styles, which register themselves with the host.
# The host is built with PKG_PLUGIN (and, for 29Sep2021, BUILD_SHARED_LIBS) and PKG_PERI.
# Hidden visibility keeps the plugin's classes from binding to a built-in copy of the
# package when the host already contains it. (The styles' name does not end in plugin.so, so
# LAMMPS_PLUGIN_PATH's automatic loading passes over it.)
add_library(pdfrac_styles MODULE pdfrac_plugin.cpp ${PDFRAC_STYLE_SOURCES} ${PDFRAC_CORE_SOURCES})
target_include_directories(pdfrac_styles PRIVATE ${PDFRAC_DIR}/src)
target_compile_definitions(pdfrac_styles PRIVATE ${PDFRAC_DEFINITIONS})
target_link_libraries(pdfrac_styles PRIVATE lammps)
target_compile_options(pdfrac_styles PRIVATE ${PDFRAC_CXX_FLAGS})
set_target_properties(pdfrac_styles PROPERTIES PREFIX "" SUFFIX ".so"
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

# the loader takes LAMMPS's headers only (its LAMMPS symbols come from the host)
function(pdfrac_plugin_loader target claimed)
  add_library(${target} MODULE pdfrac_plugin_loader.cpp)
  target_include_directories(${target} PRIVATE
    $<TARGET_PROPERTY:lammps,INTERFACE_INCLUDE_DIRECTORIES> ${LAMMPS_SOURCE_DIR}/src)
  target_compile_definitions(${target} PRIVATE ${PDFRAC_DEFINITIONS}
    PDFRAC_PLUGIN_CLAIMED_VERSION=${claimed} $<TARGET_PROPERTY:lammps,INTERFACE_COMPILE_DEFINITIONS>)
  target_link_libraries(${target} PRIVATE ${CMAKE_DL_LIBS})
  set_target_properties(${target} PROPERTIES PREFIX "" SUFFIX ".so"
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  add_dependencies(${target} pdfrac_styles)
endfunction()
pdfrac_plugin_loader(pdfracplugin ${LAMMPS_VERSION_NUMBER})

# for the tests: a loader that says it was built for another LAMMPS version
if(PDFRAC_BUILD_TESTS)
  math(EXPR _pdfrac_other "${LAMMPS_VERSION_NUMBER} - 10000")
  pdfrac_plugin_loader(pdfrac_test_foreign_loader ${_pdfrac_other})
  set_target_properties(pdfrac_test_foreign_loader PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endif()

# The package as a LAMMPS plugin: `plugin load pdfracplugin.so` in a LAMMPS of the same
# version built with PKG_PLUGIN (and, for 29Sep2021, BUILD_SHARED_LIBS).
# Hidden visibility keeps the plugin's classes from binding to a built-in copy of the
# package when the host already contains it.
add_library(pdfracplugin MODULE pdfrac_plugin.cpp ${PDFRAC_STYLE_SOURCES} ${PDFRAC_CORE_SOURCES})
target_include_directories(pdfracplugin PRIVATE ${PDFRAC_DIR}/src)
target_compile_definitions(pdfracplugin PRIVATE LAMMPS_VERSION_NUMBER=${LAMMPS_VERSION_NUMBER})
target_link_libraries(pdfracplugin PRIVATE lammps)
target_compile_options(pdfracplugin PRIVATE ${PDFRAC_CXX_FLAGS})
set_target_properties(pdfracplugin PROPERTIES PREFIX "" SUFFIX ".so"
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

# libFuzzer targets for the readers of files other people write (scripts/fuzz
# builds them with clang in build-fuzz/ and runs each for a bounded time).
# Each target is one source, sometimes built twice with a define.
#
# A reader uses a handful of polydem's translation units (a link map of the
# targets built on the whole module libraries pulled in only the files listed
# below). Linking those files alone, compiled as in their module (its include
# view and dependencies), keeps the instrumented build to about ten files
# instead of every module (CGAL's exact_*.cpp alone took minutes): CI builds
# and runs the targets in scripts/test. A reader that starts to use another
# file fails to link here with an undefined reference: add the file.
polydem_view_of(tools POLYDEM_VIEW_fuzz)

# polydem_fuzz_units(<name> <module> <file>... [DEPS <dep>...]): an object
# library of src/<module>/<file>... compiled against the module's include view.
function(polydem_fuzz_units name module)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "" "DEPS")
  polydem_view_of(${module} view)
  list(TRANSFORM arg_UNPARSED_ARGUMENTS PREPEND ${PROJECT_SOURCE_DIR}/src/${module}/)
  add_library(${name} OBJECT ${arg_UNPARSED_ARGUMENTS})
  target_include_directories(${name} PRIVATE ${view})
  target_link_libraries(${name} PUBLIC Eigen3::Eigen ${arg_DEPS})
endfunction()
polydem_fuzz_units(fuzz_units_geometry geometry convex_shape.cpp)
polydem_fuzz_units(fuzz_units_io io library_read.cpp library_write.cpp atomic_file.cpp DEPS nlohmann_json::nlohmann_json)
polydem_fuzz_units(fuzz_units_gradation gradation curve.cpp curve_io.cpp DEPS tomlplusplus::tomlplusplus)
polydem_fuzz_units(fuzz_units_scenes scenes scene_file.cpp DEPS tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)

# polydem_fuzz_target(<name> <source> UNITS <object library>... [DEFINES <d>...])
function(polydem_fuzz_target name source)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "" "UNITS;DEFINES")
  set(objects "")
  foreach(u ${arg_UNITS})
    list(APPEND objects $<TARGET_OBJECTS:${u}>)
  endforeach()
  add_executable(${name} ${source} ${objects})
  target_compile_definitions(${name} PRIVATE ${arg_DEFINES})
  target_include_directories(${name} PRIVATE ${POLYDEM_VIEW_fuzz} ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${arg_UNITS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()
set(library_units fuzz_units_io fuzz_units_geometry)
polydem_fuzz_target(fuzz_library_json fuzz_library.cpp UNITS ${library_units})
polydem_fuzz_target(fuzz_library_cbor fuzz_library.cpp UNITS ${library_units} DEFINES POLYDEM_FUZZ_CBOR)
polydem_fuzz_target(fuzz_gradation_csv fuzz_gradation.cpp UNITS fuzz_units_gradation)
polydem_fuzz_target(fuzz_gradation_toml fuzz_gradation.cpp UNITS fuzz_units_gradation DEFINES POLYDEM_FUZZ_TOML)
polydem_fuzz_target(fuzz_scene fuzz_scene.cpp UNITS fuzz_units_scenes)

# One static library, one folder per subsystem. Sources are globbed per folder
# so that subsystems grow without touching this file.
set(POLYDEM_WARNINGS -Wall -Wextra -Wpedantic -Wno-unused-parameter)

# The exact-geometry units are the only ones that see CGAL; they form their own
# object library so that CGAL's include paths and flags stay out of the rest.
file(GLOB POLYDEM_EXACT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/geometry/exact_*.cpp)
add_library(polydem_exact OBJECT ${POLYDEM_EXACT_SOURCES})
target_include_directories(polydem_exact PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(polydem_exact PUBLIC Eigen3::Eigen PRIVATE CGAL::CGAL)
target_compile_options(polydem_exact PRIVATE ${POLYDEM_WARNINGS})
set_target_properties(polydem_exact PROPERTIES POSITION_INDEPENDENT_CODE ON)

# VTK is likewise confined to the VTK writer.
file(GLOB POLYDEM_VTK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io/vtk_*.cpp)

file(GLOB POLYDEM_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/util/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/geometry/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/gradation/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/contact/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/dynamics/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/scenes/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp)
list(REMOVE_ITEM POLYDEM_SOURCES ${POLYDEM_EXACT_SOURCES} ${POLYDEM_VTK_SOURCES})

if(POLYDEM_VTK_SOURCES)
  add_library(polydem_vtk OBJECT ${POLYDEM_VTK_SOURCES})
  target_include_directories(polydem_vtk PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(polydem_vtk PUBLIC Eigen3::Eigen PRIVATE ${VTK_LIBRARIES})
  target_compile_options(polydem_vtk PRIVATE ${POLYDEM_WARNINGS})
  set(POLYDEM_VTK_OBJECTS $<TARGET_OBJECTS:polydem_vtk>)
endif()

add_library(polydem STATIC ${POLYDEM_SOURCES} $<TARGET_OBJECTS:polydem_exact> ${POLYDEM_VTK_OBJECTS})
target_include_directories(polydem PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_compile_options(polydem PRIVATE ${POLYDEM_WARNINGS})
target_link_libraries(polydem
  PUBLIC Eigen3::Eigen TBB::tbb
  PRIVATE CGAL::CGAL embree ${VTK_LIBRARIES} tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)

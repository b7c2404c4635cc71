cmake_minimum_required(VERSION 3.18)
project(yade-superellipsoid VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")

include(cmake/YadeEnvironment.cmake)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
# The headers and library of the Python yade runs, not of whichever comes first on PATH.
set(Python3_EXECUTABLE ${YADE_PYTHON})
set(Python3_INCLUDE_DIR ${YADE_PYTHON_INCLUDE_DIR})
set(Python3_LIBRARY ${YADE_PYTHON_LIBRARY})
find_package(Python3 ${YADE_PYTHON_VERSION} EXACT REQUIRED COMPONENTS Development)
find_package(Boost 1.74 REQUIRED COMPONENTS python${YADE_PYTHON_TAG} serialization log system thread filesystem iostreams regex date_time chrono atomic)
find_package(MPI REQUIRED COMPONENTS CXX)

# Geometry and contact math: Eigen only, fast to compile, unit-tested on its own. Its usage requirements sit on an
# interface target, so that the YADE translation units below compile while the math library is still being built.
add_library(superellipsoid_math_usage INTERFACE)
target_include_directories(superellipsoid_math_usage INTERFACE pkg/superellipsoid/math)
target_link_libraries(superellipsoid_math_usage INTERFACE Eigen3::Eigen)
target_compile_definitions(superellipsoid_math_usage INTERFACE EIGEN_DONT_VECTORIZE EIGEN_DONT_ALIGN EIGEN_DISABLE_UNALIGNED_ARRAY_ASSERT)
file(GLOB MATH_SOURCES CONFIGURE_DEPENDS pkg/superellipsoid/math/*.cpp)
add_library(superellipsoid_math STATIC ${MATH_SOURCES})
target_link_libraries(superellipsoid_math PUBLIC superellipsoid_math_usage)
# -O3 (no fast-math, so bit-identical results): the pair solver 0.86-0.90x the time of -O2 (tests/unit/bench_contact).
target_compile_options(superellipsoid_math PRIVATE -Wall -Wextra -O3)

# A library of translation units that include YADE's headers (minutes each). They compile as an object library
# (NAME_objects), which waits for no other target, so that the plugin's and the renderer's all compile in parallel;
# the shared library NAME is linked from it afterwards. IMPORTED: further imported targets whose headers the sources
# use; LINK: the project's own libraries NAME links besides the math library and YADE's.
function(yade_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;IMPORTED;LINK" ${ARGN})
  set(_usage Python3::Python Boost::python${YADE_PYTHON_TAG} Boost::serialization Boost::log Boost::system Boost::thread
    OpenMP::OpenMP_CXX MPI::MPI_CXX ${ARG_IMPORTED})
  add_library(${name}_objects OBJECT ${ARG_SOURCES})
  target_include_directories(${name}_objects PRIVATE ${YADE_INCLUDE_DIRS} pkg)
  target_compile_definitions(${name}_objects PRIVATE ${YADE_COMPILE_DEFINITIONS} ${YADE_ABI_DEFINITIONS})
  target_link_libraries(${name}_objects PRIVATE superellipsoid_math_usage ${_usage})
  add_library(${name} SHARED $<TARGET_OBJECTS:${name}_objects>)
  target_link_directories(${name} PRIVATE ${YADE_LIB_DIR})
  target_link_libraries(${name} PRIVATE ${ARG_LINK} superellipsoid_math yade pkg_common ${_usage})
endfunction()

# The YADE plugin: thin adapters over the math library.
file(GLOB PLUGIN_SOURCES CONFIGURE_DEPENDS pkg/superellipsoid/yade/*.cpp)
yade_library(superellipsoid SOURCES ${PLUGIN_SOURCES} IMPORTED Boost::filesystem Boost::iostreams Boost::regex LINK pkg_dem)
set_target_properties(superellipsoid PROPERTIES INSTALL_RPATH "${YADE_LIB_DIR}" BUILD_WITH_INSTALL_RPATH ON)

# The GUI renderer: its own library, built only when Qt5, OpenGL and GLUT are present, so that the core plugin needs none
# of them. It resolves the core library beside it ($ORIGIN): one copy of the shape classes is loaded.
find_package(Qt5 COMPONENTS Core Gui QUIET)
find_package(OpenGL QUIET)
find_package(GLUT QUIET)
if(Qt5_FOUND AND OPENGL_FOUND AND OPENGL_GLU_FOUND AND GLUT_FOUND)
  yade_library(superellipsoid_gl SOURCES pkg/superellipsoid/gl/Gl1_Superellipsoid.cpp
    IMPORTED Qt5::Core Qt5::Gui OpenGL::GL OpenGL::GLU GLUT::GLUT LINK superellipsoid)
  set_target_properties(superellipsoid_gl PROPERTIES INSTALL_RPATH "$ORIGIN;${YADE_LIB_DIR}" BUILD_WITH_INSTALL_RPATH ON)
  set(SUPERELLIPSOID_GL_TARGET superellipsoid_gl)
else()
  message(STATUS "GUI renderer (Gl1_Superellipsoid) not built: Qt5 (qtbase5-dev), OpenGL/GLU (libglu1-mesa-dev) or GLUT (freeglut3-dev) missing")
endif()

# Where yade finds plugins: every lib*.so under <prefix>/lib/<arch>/yade<suffix>, recursively.
set(PLUGIN_INSTALL_DIR "${YADE_LIB_DIR}/superellipsoid" CACHE PATH "Folder (walked by yade at start-up) for the plugin")
set(PYTHON_INSTALL_DIR "${YADE_PYTHON_SITE_DIR}" CACHE PATH "Folder on yade's sys.path for the Python package")
install(TARGETS superellipsoid ${SUPERELLIPSOID_GL_TARGET} LIBRARY DESTINATION ${PLUGIN_INSTALL_DIR})
install(DIRECTORY py/superellipsoid DESTINATION ${PYTHON_INSTALL_DIR} PATTERN "__pycache__" EXCLUDE)
# The scenario scripts and the test fixtures travel with the package, so that the installed checks (yade --check) find them.
install(DIRECTORY scripts/ DESTINATION ${PYTHON_INSTALL_DIR}/superellipsoid/scripts PATTERN "__pycache__" EXCLUDE)
install(DIRECTORY tests/fixtures/ DESTINATION ${PYTHON_INSTALL_DIR}/superellipsoid/fixtures)
# Our checks beside YADE's own, so that `yade --check` runs them too.
file(GLOB CHECK_SCRIPTS tests/checks/check*.py)
install(FILES ${CHECK_SCRIPTS} DESTINATION ${YADE_LIB_DIR}/py/yade/tests/checks)

# A YADE_PREFIX overlay inside the build tree, so that tests load this build's plugin, not an installed copy.
set(OVERLAY_DIR ${CMAKE_BINARY_DIR}/overlay)
set(OVERLAY_LIB_DIR ${OVERLAY_DIR}/lib/${YADE_MULTIARCH}/yade${YADE_SUFFIX})
file(MAKE_DIRECTORY ${OVERLAY_LIB_DIR}/superellipsoid)
file(CREATE_LINK ${YADE_LIB_DIR}/py ${OVERLAY_LIB_DIR}/py SYMBOLIC)
foreach(_target superellipsoid ${SUPERELLIPSOID_GL_TARGET})
  add_custom_command(TARGET ${_target} POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E copy $<TARGET_FILE:${_target}> ${OVERLAY_LIB_DIR}/superellipsoid/)
endforeach()

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()

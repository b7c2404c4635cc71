# Finds the installed (Debian) YADE, its matching header tree, the ABI-relevant defines and the object sizes its
# binaries allocate. Sets YADE_LIB_DIR, YADE_VERSION, YADE_COMPILE_DEFINITIONS, YADE_ABI_DEFINITIONS, YADE_INCLUDE_DIRS.

# The installed launcher tells the rest: its prefix, and (shebang) the Python yade runs; that Python gives the
# architecture's library folder name and its site-packages folder.
find_program(YADE_LAUNCHER yade DOC "The installed yade launcher")
if(NOT YADE_LAUNCHER)
  message(FATAL_ERROR "No yade launcher on PATH (install it with: apt-get install yade).")
endif()
file(STRINGS "${YADE_LAUNCHER}" _shebang LIMIT_COUNT 1)
string(REGEX REPLACE "^#! *([^ ]+).*$" "\\1" _launcher_python "${_shebang}")
get_filename_component(_yade_launcher "${YADE_LAUNCHER}" REALPATH)  # Debian: yade -> yade-double
get_filename_component(_yade_name "${_yade_launcher}" NAME)
string(REGEX REPLACE "^yade" "" _yade_suffix "${_yade_name}")
get_filename_component(_yade_prefix "${_yade_launcher}" DIRECTORY)
get_filename_component(_yade_prefix "${_yade_prefix}" DIRECTORY)
set(YADE_PYTHON "${_launcher_python}" CACHE FILEPATH "The Python that yade runs (from the launcher's first line)")

# Runs a line of Python with yade's interpreter; `out` becomes the list of the lines it prints, or configuration stops
# with `failure`.
function(run_yade_python out code failure)
  execute_process(COMMAND ${CMAKE_COMMAND} -E env HOME=${CMAKE_BINARY_DIR} YADE_PREFIX=${_yade_prefix} ${YADE_PYTHON} -c "${code}"
    OUTPUT_VARIABLE _output RESULT_VARIABLE _rc OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_VARIABLE _error)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "${failure}: ${_error}")
  endif()
  string(REPLACE "\n" ";" _output "${_output}")
  set(${out} "${_output}" PARENT_SCOPE)
endfunction()

run_yade_python(_python_facts "import os, site, sys, sysconfig; g = sysconfig.get_config_var; print(g('MULTIARCH')); print(site.getsitepackages()[0]); print('%d.%d' % sys.version_info[:2]); print(sysconfig.get_path('include')); print(os.path.join(g('LIBDIR'), g('LDLIBRARY')))"
  "Could not run yade's Python ${YADE_PYTHON} (first line of ${YADE_LAUNCHER})")
list(GET _python_facts 0 YADE_MULTIARCH)
list(GET _python_facts 1 YADE_PYTHON_SITE_DIR)
list(GET _python_facts 2 YADE_PYTHON_VERSION)
# That Python's own headers and library: FindPython would otherwise take them from the first pythonX.Y-config on PATH
# (pyenv, conda), another build of the same version.
list(GET _python_facts 3 YADE_PYTHON_INCLUDE_DIR)
list(GET _python_facts 4 YADE_PYTHON_LIBRARY)
string(REPLACE "." "" YADE_PYTHON_TAG "${YADE_PYTHON_VERSION}")

set(YADE_SUFFIX "${_yade_suffix}" CACHE STRING "Suffix of the installed yade build (Debian: -double, from the launcher's name)")
set(YADE_LIB_DIR "${_yade_prefix}/lib/${YADE_MULTIARCH}/yade${YADE_SUFFIX}" CACHE PATH "Folder holding libyade.so and py/")
set(YADE_SOURCE_DIR "/usr/local/src/yade-2023.02a" CACHE PATH "YADE source tree at the installed version (headers only are used)")

if(NOT EXISTS "${YADE_LIB_DIR}/libyade.so" OR NOT EXISTS "${YADE_LIB_DIR}/py/yade/config.py")
  message(FATAL_ERROR "No installed yade found in ${YADE_LIB_DIR} (install it with: apt-get install yade).")
endif()

# Version, features and precision as the installed yade reports them.
run_yade_python(_yade_config "import sys; sys.path.insert(0, '${YADE_LIB_DIR}/py/yade'); import config as c; print(c.version); print(':'.join(f for f in c.features if f)); print(c.highPrecisionBits, c.highPrecisionDecimalPlaces)"
  "Could not read the installed yade's configuration (${YADE_LIB_DIR}/py/yade/config.py)")
list(GET _yade_config 0 YADE_VERSION)
list(GET _yade_config 1 _features)
list(GET _yade_config 2 _precision)
string(REPLACE ":" ";" YADE_FEATURES "${_features}")
separate_arguments(_precision)
list(GET _precision 0 YADE_REAL_BIT)
list(GET _precision 1 YADE_REAL_DEC)
if(NOT YADE_REAL_BIT EQUAL 64)
  message(FATAL_ERROR "The installed yade uses ${YADE_REAL_BIT}-bit Real; this plugin supports only the double build (64).")
endif()

# Header tree: present, and at the installed version.
if(NOT EXISTS "${YADE_SOURCE_DIR}/core/Shape.hpp")
  message(FATAL_ERROR
    "YADE headers not found: ${YADE_SOURCE_DIR}/core/Shape.hpp is missing.\n"
    "Get YADE's source at the installed version ${YADE_VERSION}, e.g.\n"
    "  git clone --depth 1 --branch ${YADE_VERSION} https://gitlab.com/yade-dev/trunk.git ${YADE_SOURCE_DIR}\n"
    "or pass -DYADE_SOURCE_DIR=/path/to/yade-${YADE_VERSION} (./setup.sh does this for you).")
endif()
file(STRINGS "${YADE_SOURCE_DIR}/RELEASE" _header_version LIMIT_COUNT 1)
string(STRIP "${_header_version}" _header_version)
if(NOT _header_version STREQUAL YADE_VERSION)
  message(FATAL_ERROR "YADE headers in ${YADE_SOURCE_DIR} are version '${_header_version}' but the installed yade is '${YADE_VERSION}'. "
                      "Class layouts would not match; point YADE_SOURCE_DIR at the ${YADE_VERSION} tree.")
endif()

# Defines that follow from the installed yade's features. Features whose define would pull in headers a shape plugin
# does not need and that change no layout (CGAL, flow engines) are left out.
set(_feature_defines # FEATURE:DEFINE,DEFINE
  LOGGER:YADE_BOOST_LOG,BOOST_LOG_DYN_LINK,MAX_LOG_LEVEL=5 OPENMP:YADE_OPENMP MPI:YADE_MPI QT5:YADE_QT5,YADE_OPENGL
  FEMLIKE:YADE_FEM VTK:YADE_VTK GTS:YADE_GTS GL2PS:YADE_GL2PS COMPLEX_MP:YADE_COMPLEX_MP LS_DEM:YADE_LS_DEM
  POTENTIAL_PARTICLES:YADE_POTENTIAL_PARTICLES SPH:YADE_SPH LIQMIGRATION:YADE_LIQMIGRATION DEFORM:YADE_DEFORM
  POTENTIAL_BLOCKS:YADE_POTENTIAL_BLOCKS MASK_ARBITRARY:YADE_MASK_ARBITRARY)
set(YADE_COMPILE_DEFINITIONS YADE_REAL_BIT=${YADE_REAL_BIT} YADE_REAL_DEC=${YADE_REAL_DEC} YADE_ODEINT
    EIGEN_DONT_VECTORIZE EIGEN_DONT_ALIGN EIGEN_DISABLE_UNALIGNED_ARRAY_ASSERT)
foreach(_entry ${_feature_defines})
  string(REPLACE ":" ";" _entry "${_entry}")
  list(GET _entry 0 _feature)
  list(GET _entry 1 _defines)
  if(_feature IN_LIST YADE_FEATURES)
    string(REPLACE "," ";" _defines "${_defines}")
    list(APPEND YADE_COMPILE_DEFINITIONS ${_defines})
  endif()
endforeach()
message(STATUS "yade ${YADE_VERSION} (${YADE_LIB_DIR}); features: ${YADE_FEATURES}")
message(STATUS "yade defines: ${YADE_COMPILE_DEFINITIONS}")

# ABI guard: the sizes Debian's binaries allocate (the constant each exported yade::CreateT() passes to operator new),
# compared with sizeof(T) in the plugin by static_assert (pkg/superellipsoid/yade/AbiGuard.cpp).
set(YADE_ABI_DEFINITIONS "")
foreach(_type Scene Body State Shape Interaction ScGeom)
  execute_process(
    COMMAND sh -c "addr=$(nm -D --defined-only '${YADE_LIB_DIR}/libpkg_dem.so' | c++filt | grep -E ' yade::Create${_type}\\(\\)$' | cut -d' ' -f1); \
                   [ -n \"$addr\" ] && objdump -d --no-show-raw-insn --start-address=0x$addr --stop-address=$(printf '0x%x' $((0x$addr + 32))) '${YADE_LIB_DIR}/libpkg_dem.so' \
                   | sed -n 's/.*mov *\\$0x\\([0-9a-f]*\\),%edi.*/\\1/p' | head -1"
    OUTPUT_VARIABLE _hex OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _rc)
  if(NOT _hex MATCHES "^[0-9a-f]+$")
    message(FATAL_ERROR "ABI guard: could not read sizeof(${_type}) from ${YADE_LIB_DIR}/libpkg_dem.so (needs nm, c++filt, objdump from binutils).")
  endif()
  math(EXPR _size "0x${_hex}")
  list(APPEND YADE_ABI_DEFINITIONS YADE_ABI_SIZEOF_${_type}=${_size})
endforeach()
message(STATUS "sizes allocated by the installed yade: ${YADE_ABI_DEFINITIONS}")

set(YADE_INCLUDE_DIRS ${YADE_SOURCE_DIR})

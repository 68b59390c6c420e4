# The tandem binary with the static archives of its third-party libraries (TANDEM_STATIC_DEPS).
#
# Loading 29 shared libraries (Ceres' glog, gflags, SuiteSparse, CXSparse, ATLAS/LAPACK, gfortran, ...;
# Ceres itself is a static archive in Debian) cost ~3.5 ms of every run's start-up, ~2 % of
# `tandem run -e ekf` on a 600 s, 200 Hz log (docs/ekf.md, speed). With this the binary links the
# archives of the same packages (libceres-dev's dependencies ship both) and libstdc++/libgcc statically;
# what stays shared is libc, libm, libunwind (its archive is not position independent) and METIS (no
# archive in Debian). Same code, same outputs. Only the tandem target: tests and benchmarks link as before.
#
# Each substitution is chosen per linked target: `$<TARGET_PROPERTY:TANDEM_STATIC_DEPS>` in a link
# dependency is evaluated on the target being linked (set on tandem in apps/CMakeLists.txt).
#
# Sets TANDEM_STATIC_DEPS_ACTIVE, TANDEM_YAML_CPP and TANDEM_GEOGRAPHICLIB (what io/config and geodesy link).

set(TANDEM_YAML_CPP yaml-cpp)
set(TANDEM_GEOGRAPHICLIB PkgConfig::GEOLIB)
set(TANDEM_STATIC_DEPS_ACTIVE OFF)
if(NOT (TANDEM_STATIC_DEPS AND TANDEM_RELEASE_GCC))
  return()
endif()

# Archives in link order (each one's dependencies after it). BLAS/LAPACK are Debian alternatives:
# an archive is used only where it resolves to the same implementation's directory as the shared one.
set(_tandem_archives glog gflags spqr cholmod amd camd ccolamd colamd suitesparseconfig cxsparse lapack f77blas
                     cblas atlas blas)
set(_tandem_static "")
foreach(name ${_tandem_archives})
  find_library(TANDEM_ARCHIVE_${name} NAMES lib${name}.a)
  find_library(TANDEM_SHARED_${name} NAMES lib${name}.so lib${name}.so.3)
  if(NOT TANDEM_ARCHIVE_${name})
    message(STATUS "TANDEM_STATIC_DEPS: no lib${name}.a: the tandem binary links the shared libraries")
    return()
  endif()
  if(TANDEM_SHARED_${name})
    get_filename_component(_a "${TANDEM_ARCHIVE_${name}}" REALPATH)
    get_filename_component(_s "${TANDEM_SHARED_${name}}" REALPATH)
    get_filename_component(_a "${_a}" DIRECTORY)
    get_filename_component(_s "${_s}" DIRECTORY)
    if(NOT _a STREQUAL _s)
      message(STATUS "TANDEM_STATIC_DEPS: lib${name}.a (${_a}) is not the shared library's (${_s}) implementation")
      return()
    endif()
  endif()
  list(APPEND _tandem_static "${TANDEM_ARCHIVE_${name}}")
endforeach()
foreach(name gfortran quadmath gomp)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=lib${name}.a OUTPUT_VARIABLE _p
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT IS_ABSOLUTE "${_p}" OR NOT EXISTS "${_p}")
    message(STATUS "TANDEM_STATIC_DEPS: the compiler has no lib${name}.a: the tandem binary links the shared libraries")
    return()
  endif()
  list(APPEND _tandem_static "${_p}")
endforeach()
find_library(TANDEM_SHARED_unwind NAMES libunwind.so libunwind.so.8)
find_library(TANDEM_SHARED_metis NAMES libmetis.so libmetis.so.5)
find_library(TANDEM_ARCHIVE_yaml_cpp NAMES libyaml-cpp.a)
find_library(TANDEM_ARCHIVE_geographiclib NAMES libGeographicLib.a)
foreach(v TANDEM_SHARED_unwind TANDEM_SHARED_metis TANDEM_ARCHIVE_yaml_cpp TANDEM_ARCHIVE_geographiclib)
  if(NOT ${v})
    message(STATUS "TANDEM_STATIC_DEPS: ${v} not found: the tandem binary links the shared libraries")
    return()
  endif()
endforeach()
list(APPEND _tandem_static "${TANDEM_SHARED_unwind}" "${TANDEM_SHARED_metis}" Threads::Threads rt dl)

set(_on "$<BOOL:$<TARGET_PROPERTY:TANDEM_STATIC_DEPS>>")
get_target_property(_ceres_deps Ceres::ceres INTERFACE_LINK_LIBRARIES)
# Eigen3::Eigen (headers) whichever the choice.
list(REMOVE_ITEM _ceres_deps Eigen3::Eigen)
string(REPLACE ";" "$<SEMICOLON>" _ceres_deps_one "${_ceres_deps}")
string(REPLACE ";" "$<SEMICOLON>" _static_one "${_tandem_static}")
set_target_properties(Ceres::ceres PROPERTIES INTERFACE_LINK_LIBRARIES
  "Eigen3::Eigen;$<IF:${_on},${_static_one},${_ceres_deps_one}>")
set(TANDEM_YAML_CPP "$<IF:${_on},${TANDEM_ARCHIVE_yaml_cpp},yaml-cpp>")
set(TANDEM_GEOGRAPHICLIB "$<IF:${_on},${TANDEM_ARCHIVE_geographiclib},PkgConfig::GEOLIB>")
set(TANDEM_STATIC_DEPS_ACTIVE ON)
message(STATUS "TANDEM_STATIC_DEPS: the tandem binary links the static archives of its third-party libraries")

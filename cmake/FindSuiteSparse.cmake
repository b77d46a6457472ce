# Finds the SuiteSparse pieces hquad uses (CHOLMOD, UMFPACK, SPQR and their
# orderings) as Debian's libsuitesparse-dev installs them, which ships no
# CMake config of its own. Defines the imported target SuiteSparse::SuiteSparse.
find_path(SuiteSparse_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
set(_ss_libs cholmod umfpack spqr amd colamd camd ccolamd suitesparseconfig)
set(SuiteSparse_LIBRARIES)
foreach(_l ${_ss_libs})
  find_library(SuiteSparse_${_l}_LIBRARY ${_l})
  if(SuiteSparse_${_l}_LIBRARY)
    list(APPEND SuiteSparse_LIBRARIES ${SuiteSparse_${_l}_LIBRARY})
  endif()
endforeach()
find_package(BLAS)
find_package(LAPACK)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(SuiteSparse REQUIRED_VARS SuiteSparse_INCLUDE_DIR
  SuiteSparse_cholmod_LIBRARY SuiteSparse_umfpack_LIBRARY SuiteSparse_spqr_LIBRARY)
if(SuiteSparse_FOUND AND NOT TARGET SuiteSparse::SuiteSparse)
  add_library(SuiteSparse::SuiteSparse INTERFACE IMPORTED)
  set_target_properties(SuiteSparse::SuiteSparse PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${SuiteSparse_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${SuiteSparse_LIBRARIES};${LAPACK_LIBRARIES};${BLAS_LIBRARIES}")
endif()

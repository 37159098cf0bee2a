# Finds the parts of SuiteSparse the solver uses: LDL (sparse LDL^T),
# AMD (fill-reducing ordering) and SuiteSparse_config. Debian's
# libsuitesparse-dev 5.x ships no CMake package for them, hence this module.
#
# Defines the imported target SuiteSparse::LDL (which links AMD and config).

find_path(SuiteSparseLDL_INCLUDE_DIR ldl.h PATH_SUFFIXES suitesparse)
find_library(SuiteSparseLDL_LDL_LIBRARY ldl)
find_library(SuiteSparseLDL_AMD_LIBRARY amd)
find_library(SuiteSparseLDL_CONFIG_LIBRARY suitesparseconfig)

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(SuiteSparseLDL
  REQUIRED_VARS SuiteSparseLDL_INCLUDE_DIR SuiteSparseLDL_LDL_LIBRARY
                SuiteSparseLDL_AMD_LIBRARY SuiteSparseLDL_CONFIG_LIBRARY)

if(SuiteSparseLDL_FOUND AND NOT TARGET SuiteSparse::LDL)
  add_library(SuiteSparse::AMD UNKNOWN IMPORTED)
  set_target_properties(SuiteSparse::AMD PROPERTIES
    IMPORTED_LOCATION "${SuiteSparseLDL_AMD_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${SuiteSparseLDL_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${SuiteSparseLDL_CONFIG_LIBRARY}")
  add_library(SuiteSparse::LDL UNKNOWN IMPORTED)
  set_target_properties(SuiteSparse::LDL PROPERTIES
    IMPORTED_LOCATION "${SuiteSparseLDL_LDL_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${SuiteSparseLDL_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "SuiteSparse::AMD")
endif()
mark_as_advanced(SuiteSparseLDL_INCLUDE_DIR SuiteSparseLDL_LDL_LIBRARY
                 SuiteSparseLDL_AMD_LIBRARY SuiteSparseLDL_CONFIG_LIBRARY)

# UMFPACK (Debian libsuitesparse-dev): the sparse indefinite LU of the uncondensed KKT system.
find_path(SKINBOT_UMFPACK_INCLUDE umfpack.h PATH_SUFFIXES suitesparse)
find_library(SKINBOT_UMFPACK_LIB umfpack)
if(NOT SKINBOT_UMFPACK_INCLUDE OR NOT SKINBOT_UMFPACK_LIB)
  message(FATAL_ERROR "skinbot: UMFPACK not found (bench_frame_solve). Install libsuitesparse-dev.")
endif()
target_include_directories(${exe} PRIVATE ${SKINBOT_UMFPACK_INCLUDE})
target_link_libraries(${exe} PRIVATE ${SKINBOT_UMFPACK_LIB})

# Extra link dependencies of the io tests (included per test executable; target ${exe}).
# Expat: an independent XML parser to read back the URDF that io::toUrdf writes.
find_package(EXPAT QUIET)
if(NOT TARGET EXPAT::EXPAT)
  message(FATAL_ERROR "skinbot: Expat not found (the io tests read URDF back with it). "
                      "Install the Debian package 'libexpat1-dev' (or run scripts/install_deps.sh).")
endif()
target_link_libraries(${exe} PRIVATE EXPAT::EXPAT)

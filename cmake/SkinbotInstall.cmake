# Install rules, the exported CMake package and the Debian package (CPack).
#
#   cmake --install build --prefix P   P/bin/skinbot, P/lib/libskinbot_<layer>.so, headers under
#                                      P/include/skinbot, the CMake package under
#                                      P/lib/cmake/skinbot, data under P/share/skinbot
#   make package (cpack -G DEB)        the same as one .deb
#
# The install is relocatable: the command finds its libraries through a relative run path
# ($ORIGIN/../lib), and the libraries find the data through a path relative to their own
# directory (core/data_dir.h), so P can be copied or moved.
include(CMakePackageConfigHelpers)

# ---- the programs and libraries ----
# Exported names: skinbot::skinbot (the umbrella library over every layer), skinbot::<layer>
# (one layer, e.g. skinbot::io) and skinbot::cli (the command, an imported executable).
install(TARGETS skinbot_lib ${SKINBOT_LAYER_LIBRARIES} skinbot EXPORT skinbotTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/skinbot)

# ---- headers: src/<layer>/**.h and the generated core/build_config.h ----
install(DIRECTORY src/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/skinbot
        FILES_MATCHING PATTERN "*.h"
        PATTERN "cli" EXCLUDE)
install(FILES ${PROJECT_BINARY_DIR}/src/generated/core/build_config.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/skinbot/core)

# ---- the CMake package ----
install(EXPORT skinbotTargets NAMESPACE skinbot::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/skinbot)
configure_package_config_file(cmake/skinbotConfig.cmake.in
  ${PROJECT_BINARY_DIR}/skinbotConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/skinbot)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/skinbotConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/skinbotConfig.cmake
              ${PROJECT_BINARY_DIR}/skinbotConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/skinbot)

# ---- data: built-in robots, report templates, fonts ----
# robots/cow holds a third-party mesh of unknown licence (robots/cow/ORIGIN.md): it is for tests
# and stays out of any installed package.
install(DIRECTORY robots report_templates DESTINATION ${CMAKE_INSTALL_DATADIR}/skinbot
        REGEX "/robots/cow$" EXCLUDE)
# The report fonts (DejaVu, free licence, copied with it): an installed skinbot does not depend
# on where the build machine kept them.
install(FILES ${SKINBOT_FONT_REGULAR} ${SKINBOT_FONT_BOLD} ${SKINBOT_FONT_MONO}
        DESTINATION ${CMAKE_INSTALL_DATADIR}/skinbot/fonts)
if(EXISTS /usr/share/doc/fonts-dejavu-core/copyright)
  install(FILES /usr/share/doc/fonts-dejavu-core/copyright
          DESTINATION ${CMAKE_INSTALL_DATADIR}/skinbot/fonts RENAME LICENSE.DejaVu)
endif()
install(FILES LICENSE README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

# ---- the Debian package (make package, or cpack -G DEB in the build tree) ----
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME skinbot)
set(CPACK_PACKAGE_VENDOR "skinbot")
# The Maintainer field (a .deb must have one): set -DSKINBOT_PACKAGE_CONTACT for a release.
set(SKINBOT_PACKAGE_CONTACT "skinbot maintainers <skinbot@localhost>" CACHE STRING
    "Maintainer of the Debian package (name <email>)")
set(CPACK_PACKAGE_CONTACT "${SKINBOT_PACKAGE_CONTACT}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# The first line is the synopsis, the rest the long description (CPack indents it).
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION "${PROJECT_DESCRIPTION}
The skinbot command designs the skeleton, skin, printed parts and molds of a
skinned quadruped robot, plans its motion with the skin attached and writes
reports, videos, servo programs and printable parts. The package also holds
the skinbot libraries, their headers and CMake package (find_package(skinbot)).")
# Depends, declared as Debian 12 package names: the packages of the shared libraries the
# command and the libraries link (their DT_NEEDED entries; tests/install/package_test.cpp
# resolves each with dpkg -S and fails naming any that no listed package provides), then the
# headers' own dependencies (a consumer's find_dependency). Declared rather than read by
# dpkg-shlibdeps, which took 18-30 s of the test's 21 s on this machine (cpack without it:
# 1.8 s); the price is no minimum versions and a list to update for another Debian release.
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "libc6, libstdc++6, libgcc-s1, libgomp1, coinor-libipopt1v5, libcholmod3, libgmp10, libmpfr6, \
libhpdf-2.3.0, libopencv-core406, libopencv-imgcodecs406, libopencv-imgproc406, \
libopencv-videoio406, libosmesa6, libtomlplusplus3, libeigen3-dev (>= 3.3), \
nlohmann-json3-dev (>= 3)")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "ffmpeg")
set(CPACK_DEBIAN_COMPRESSION_TYPE gzip)
include(CPack)

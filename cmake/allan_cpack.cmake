# CPack: `cpack -G DEB` and `cpack -G TGZ` in the build folder (or `cmake --workflow --preset package`)
# package what `cmake --install` installs: the command, its man page, the headers, liballan_io, the CMake
# package and allan.pc.
set(CPACK_PACKAGE_NAME allan)
set(CPACK_PACKAGE_VENDOR "allan")
set(CPACK_PACKAGE_CONTACT "allan maintainers <allan@invalid>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_RESOURCE_FILE_LICENSE "${PROJECT_SOURCE_DIR}/LICENSE")
set(CPACK_RESOURCE_FILE_README "${PROJECT_SOURCE_DIR}/README.md")
set(CPACK_GENERATOR TGZ DEB)
set(CPACK_STRIP_FILES TRUE)

# Debian: the run-time libraries of bin/allan (and of a shared liballan_io) from dpkg-shlibdeps, plus the
# development packages the installed headers include; zlib's and GeographicLib's are needed only to link
# allan::io, so they are recommended.
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libeigen3-dev (>= 3.4), libboost-dev (>= 1.74)")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "zlib1g-dev, libgeographiclib-dev")
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
    "The allan command and the C++17 library: headers, liballan_io, CMake and pkg-config files.")

include(CPack)

# Cross-compiles aploop for a Raspberry Pi robot (Debian 12 / Raspberry Pi OS
# 64-bit, aarch64) with Debian's g++-aarch64-linux-gnu, against the sysroot
# folder that scripts/arm64-sysroot unpacks (never the host's libraries).
# Tests run under qemu-user: CMAKE_CROSSCOMPILING_EMULATOR makes ctest and the
# test listing (cmake/AploopTestSuites.cmake) run the aarch64 programs in qemu.
# `make cross-arm64` / `make test-arm64` (docs/development.md, "Raspberry Pi").
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)

if(NOT APLOOP_ARM64_SYSROOT)
  if(DEFINED ENV{APLOOP_ARM64_SYSROOT})
    set(APLOOP_ARM64_SYSROOT $ENV{APLOOP_ARM64_SYSROOT})
  else()
    get_filename_component(APLOOP_ARM64_SYSROOT ${CMAKE_CURRENT_LIST_DIR}/../build-arm64/sysroot
                           ABSOLUTE)
  endif()
endif()
if(NOT EXISTS ${APLOOP_ARM64_SYSROOT}/usr/include/stdio.h)
  message(FATAL_ERROR "no arm64 sysroot at ${APLOOP_ARM64_SYSROOT}: run scripts/arm64-sysroot")
endif()
# try_compile projects re-read this file: hand them the sysroot.
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES APLOOP_ARM64_SYSROOT)

set(CMAKE_SYSROOT ${APLOOP_ARM64_SYSROOT})
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
# ccache's base_dir turns --sysroot into a path relative to the compiler's
# folder, which CMake then resolves from the wrong folder when it records the
# compiler's implicit include directories; with the sysroot's /usr/include
# not known as implicit, a package's -isystem .../usr/include would put the
# sysroot's glibc headers before the cross compiler's and mix two glibc
# versions. No rewriting (a base_dir nothing is under) while CMake probes
# the compiler, at configure time; the build itself still shares the cache.
set(ENV{CCACHE_BASEDIR} /nonexistent)
# Libraries, headers and CMake packages only from the sysroot; programs
# (pkg-config, protoc...) from the host.
set(CMAKE_FIND_ROOT_PATH ${APLOOP_ARM64_SYSROOT})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
# The sysroot's .pc files name /usr/...: pkg-config prefixes the sysroot.
set(ENV{PKG_CONFIG_SYSROOT_DIR} ${APLOOP_ARM64_SYSROOT})
set(ENV{PKG_CONFIG_LIBDIR}
    "${APLOOP_ARM64_SYSROOT}/usr/lib/aarch64-linux-gnu/pkgconfig:${APLOOP_ARM64_SYSROOT}/usr/share/pkgconfig")
set(ENV{PKG_CONFIG_PATH} "")
# The CPU qemu emulates: the Pi 4's Cortex-A72 (the Pi 5's A76 is alike: no
# SVE), so Highway dispatches to NEON as on the robot. -DAPLOOP_QEMU_CPU=max
# adds SVE and SVE2 (Highway then dispatches there).
set(APLOOP_QEMU_CPU cortex-a72 CACHE STRING "CPU model qemu-aarch64 emulates for the tests")
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES APLOOP_QEMU_CPU)
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64;-L;${APLOOP_ARM64_SYSROOT};-cpu;${APLOOP_QEMU_CPU})

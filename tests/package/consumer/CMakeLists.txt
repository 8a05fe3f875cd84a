# A program outside the project that uses an installed steadyhand the way a user would
# (tests/package/check_package.cmake configures it against an install prefix).
cmake_minimum_required(VERSION 3.25)
project(steadyhand_consumer LANGUAGES C)

set(WANT_VERSION "" CACHE STRING "the steadyhand version to ask find_package for")
find_package(steadyhand ${WANT_VERSION} CONFIG REQUIRED)

add_executable(consumer consumer.c)
target_link_libraries(consumer PRIVATE steadyhand::steadyhand)

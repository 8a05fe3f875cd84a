# Installs each component of a build into STAGE/<component> (what tools/package.sh does for a
# release build) and assembles the artifacts into DIST. Variables: BUILD_DIR STAGE COMPONENTS
# PYTHON ASSEMBLE SOURCE_DIR VERSION DIST [SKIP].
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE ${STAGE})
foreach(c ${COMPONENTS})
  execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --component ${c}
                          --prefix ${STAGE}/${c}
                  RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "install of component ${c} failed: ${err}")
  endif()
endforeach()
execute_process(COMMAND ${PYTHON} ${ASSEMBLE} --source ${SOURCE_DIR} --version ${VERSION}
                        --out ${DIST} --platform linux-x86_64=${STAGE} ${SKIP}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "assemble.py failed")
endif()

# cmake -DHELP2MAN=... -DAPP=<path> -DVERSION=... -DOUT=<page>.1.gz -P StyleSpheresManPage.cmake
# A man page from the app's --help: NAME is the help's first line, the description the app gives
# itself; stylespheres.h2m adds the environment and files sections. The app runs by its bare name (its folder first on PATH), so the page shows no build path.
get_filename_component(name ${APP} NAME)
get_filename_component(dir ${APP} DIRECTORY)
set(ENV{PATH} "${dir}:$ENV{PATH}")
execute_process(COMMAND ${name} --help OUTPUT_VARIABLE help RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${name} --help failed (${rc})")
endif()
string(REGEX MATCH "^[^\n]*" summary "${help}")
string(REGEX REPLACE "\\.$" "" summary "${summary}")
get_filename_component(out_dir ${OUT} DIRECTORY)
file(MAKE_DIRECTORY ${out_dir})
string(REGEX REPLACE "\\.gz$" "" page ${OUT})
execute_process(COMMAND ${HELP2MAN} --no-info --no-discard-stderr --version-string=${VERSION}
                        --name=${summary} --section=1 --include=${CMAKE_CURRENT_LIST_DIR}/stylespheres.h2m --output=${page} ${name}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "help2man failed for ${name}")
endif()
# gzip -n: no name or time stamp in the archive, so the same page gives the same bytes.
execute_process(COMMAND gzip -n -9 -f ${page} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "gzip failed for ${page}")
endif()

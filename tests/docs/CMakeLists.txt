# The apps' READMEs hold their option tables and exit codes as the programs print them
# (--help-markdown, from the option registries): scripts/option_tables.py --check fails, showing the
# difference, when a README's table has drifted from its program.
set(ss_doc_apps analogy_render sphere_calibrate make_style render_gbuffer ss_imgdiff ss_studio)
set(ss_doc_ready TRUE)
foreach(app ${ss_doc_apps})
  if(NOT TARGET ${app})
    set(ss_doc_ready FALSE)
  endif()
endforeach()
find_program(SS_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(ss_doc_ready AND SS_PYTHON3)
  add_test(NAME docs.option_tables
    COMMAND ${SS_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/option_tables.py --check ${PROJECT_BINARY_DIR})
endif()

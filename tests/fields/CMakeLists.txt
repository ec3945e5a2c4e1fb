# The registries of the camera's and the mesh loader's options (header-only, beside their structs)
# hold to the contract every registry keeps (tests/support/ss_testing/fields_contract.hpp).
if(TARGET ss_render AND TARGET ss_mesh)
  ss_add_test(fields NAME fields_test SOURCES fields_test.cpp DEPS ss::render ss::mesh)
endif()

# blender.addon where blender is not installed: a failure that says why, never a silent skip.
message(FATAL_ERROR "blender.addon: blender is not installed (scripts/setup.sh installs it: apt-get install blender); "
                    "configure with -DSS_BLENDER_TEST=OFF to build without this test")

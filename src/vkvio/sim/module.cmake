# The simulator finds the shipped scenes, calibrations and trajectories (data/) by name through
# the source tree it was built from, unless $VKVIO_DATA_DIR names another data folder.
target_compile_definitions(${vkvio_module_target} PRIVATE VKVIO_REPO_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

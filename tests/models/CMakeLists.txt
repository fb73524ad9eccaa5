sixpack_module_tests(models)
# The network's tests run on the synthetic frames of tests/losses (the whole-model gradient check,
# which needs the losses, lives there too).
target_sources(models_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/losses/pair_testing.cpp)

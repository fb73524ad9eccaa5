# The whole-model gradient check and the over-fitting test run the network on the losses.
sixpack_module_tests(losses sixpack_models)

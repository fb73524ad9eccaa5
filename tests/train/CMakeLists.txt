sixpack_module_tests(train)

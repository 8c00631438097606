# Bad-input tests: the real pcdgen binary on the broken specs in specs/ (see bad_input_test.cpp).
pcdgen_test(bad_input_test bad_input_test.cpp)

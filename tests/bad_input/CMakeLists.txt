# bad-input tests: see bad_input_test.cpp

omnisim_test(sweep_test SOURCES sweep_file_test.cpp merge_test.cpp DEPS sweep config runner)
omnisim_test(sweep_cli_test SOURCES sweep_cli_test.cpp DEPS test_support)

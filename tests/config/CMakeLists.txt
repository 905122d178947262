wtim_add_gtest(NAME config_test SOURCES model_config_test.cpp config_reader_test.cpp LIBS wtim::config)

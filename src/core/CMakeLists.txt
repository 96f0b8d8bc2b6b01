aploop_module(core
  SOURCES atomic_file.cpp csv.cpp progress.cpp
  TESTS csv_test.cpp atomic_file_test.cpp)

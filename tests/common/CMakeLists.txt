beamguide_test(common_test
  SOURCES threads_test.cc task_pool_test.cc config_reader_test.cc sha256_test.cc philox_test.cc utf8_test.cc
  LINK beamguide_common)

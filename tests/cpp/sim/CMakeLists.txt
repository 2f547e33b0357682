rcc_add_gtest(rcc_sim_test SOURCES world_test.cc LIBS rcc_sim)

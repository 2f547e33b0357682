rcc_add_gtest(gate_test SOURCES packet_gate_test.cc lcm_reassembler_test.cc lcm_gate_test.cc channel_filter_test.cc
              LIBS rcc_gate)

mush_add_catch_test(test_exchange_message test_message.cpp fill.cpp LIBS mush_exchange)
mush_add_catch_test(test_exchange_channel test_channel.cpp fill.cpp LIBS mush_exchange LABELS faults)

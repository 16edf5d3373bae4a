#pragma once
// Test helper: a message of a spec filled with reproducible pseudo-random values.
#include "exchange/message.hpp"

#include <map>

mush::exchange::Message filled_message(const mush::exchange::MessageSpec& spec,
                                       const std::map<std::string, size_t>& dims, uint64_t seed);

#pragma once
// What a decoded message must hold beyond its schema (names, types, shapes, units, checked by
// Message::decode): a command the receiver knows, finite numbers only, and each dataset's value
// range from the schema (a positive radius or mass, a fraction in [0, 1], an index inside the
// dimension it indexes, a known node code). A NaN or an infinity crossing the exchange means the
// sender blew up; it is refused where it arrives, naming the dataset and the element, instead of
// spreading through the other solver (or into an integer cast or an index in the mapping).
#include "message.hpp"

namespace mush::exchange {

// Throws SchemaError naming the message, the dataset and the first bad element.
void check_values(const Message& m);

} // namespace mush::exchange

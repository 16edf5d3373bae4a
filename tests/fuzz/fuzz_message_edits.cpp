// libFuzzer harness: the exchange-buffer reader (Message::decode, check_complete, check_values:
// what Channel::receive_into runs on every image that arrives) on well-formed HDF5 images: a good
// message of each kind (tests/fuzz/base/<message>.h5; the first input byte picks it) edited as
// the rest of the input says (h5_edits.hpp). A dem_state that passes is then mapped onto a
// lattice, as the coupler does.
#include "exchange/message.hpp"
#include "exchange/schema.hpp"
#include "exchange/value_check.hpp"
#include "h5_edits.hpp"
#include "mapping.hpp"

#include <fstream>
#include <iterator>

namespace {
std::vector<std::byte> read_base(const std::string& name) {
    std::ifstream in(std::string(MUSH_FUZZ_BASE_DIR "/") + name + ".h5", std::ios::binary);
    std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto* b = reinterpret_cast<const std::byte*>(s.data());
    return std::vector<std::byte>(b, b + s.size());
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace mush::exchange;
    static const std::vector<const MessageSpec*> specs = all_messages();
    static std::vector<std::vector<std::byte>> bases;
    if (bases.empty())
        for (const auto* s : specs)
            bases.push_back(read_base(s->name));
    if (size == 0)
        return 0;
    const size_t k = data[0] % specs.size();
    std::vector<std::byte> image;
    if (bases[k].empty() || !mush::fuzz::edited_image(bases[k], data + 1, size - 1, image))
        return 0;
    try {
        Message m = Message::decode(*specs[k], image.data(), image.size());
        m.check_complete();
        check_values(m);
        if (specs[k] == &dem_state()) {
            mush::coupler::LatticeGeometry g;
            g.nx = 16;
            g.ny = 16;
            g.dx = 1e-4;
            mush::coupler::Mapping map(g, {});
            Message lbm_in(lbm_input());
            map.to_lattice(m, lbm_in);
        }
    } catch (const std::exception&) {
    }
    return 0;
}
